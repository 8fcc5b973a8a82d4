#include "io/dicom_series.h"
#include "core/read_faults.h"

#include <gdcmImageReader.h>
#include <gdcmReader.h>
#include <gdcmStringFilter.h>
#include <gdcmTrace.h>

#include <algorithm>
#include <csignal>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <new>
#include <optional>
#include <sstream>

#include "core/log.h"
#include "io/dicom_element_walk.h"
#include "io/dicom_series_layout.h"
#include "io/dicom_slice_header.h"
#include "io/file_util.h"
#include "io/parser_protocol.h"
#include "io/subprocess.h"

namespace af::io {

namespace fs = std::filesystem;

namespace {

// Set while the parsing runs in the forked child: log lines and "now parsing file X" go to the
// parent over the pipe (the child must not take the logger's lock, which another thread of the
// parent may have held at fork time), so that an abort can name the file.
ChildChannel* gChannel = nullptr;

void note(const std::string& message) {
  if (gChannel) gChannel->send('N', message);
  else logInfo(message);
}
void parsing(const std::string& path) {
  if (gChannel) gChannel->send('F', path);
}

// Candidate files: regular, not hidden (".DS_Store", editor backups), sorted for stable messages.
Result<std::vector<std::string>> listFiles(const std::string& folder) {
  if (!isDirectory(folder)) return makeError(ErrorCode::IoError, "'" + folder + "' is not a folder");
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.empty() || name[0] == '.') continue;
    std::error_code fileEc;
    if (entry.is_regular_file(fileEc)) files.push_back(entry.path().string());
  }
  if (ec) return makeError(ErrorCode::IoError, "cannot list '" + folder + "': " + ec.message());
  std::sort(files.begin(), files.end());
  return files;
}

// Copies one decoded slice into the volume (k-th slice), converting when asked.
void storeSlice(const std::vector<char>& pixels, const SliceHeader& s, bool toPhysicalFloat, bool widen8,
                Volume& volume, int64_t k) {
  const size_t count = size_t(s.rows) * size_t(s.columns);
  const int64_t base = k * int64_t(count);
  if (!toPhysicalFloat && !widen8) {
    std::memcpy(volume.bytes().data() + size_t(base) * volume.voxelSize(), pixels.data(), count * volume.voxelSize());
    return;
  }
  for (size_t p = 0; p < count; ++p) {
    double stored = 0.0;
    if (s.bitsAllocated == 8) {
      stored = s.pixelRepresentation ? double(int8_t(pixels[p])) : double(uint8_t(pixels[p]));
    } else if (s.pixelRepresentation) {
      int16_t v; std::memcpy(&v, &pixels[p * 2], 2); stored = v;
    } else {
      uint16_t v; std::memcpy(&v, &pixels[p * 2], 2); stored = v;
    }
    volume.setStored(base + int64_t(p), toPhysicalFloat ? s.rescaleSlope * stored + s.rescaleIntercept : stored);
  }
}

Result<std::vector<char>> readSlicePixels(const SliceHeader& s) {
  parsing(s.path);
  {
    // Pixel Data that holds enough for Rows x Columns but claims far more than the file has:
    // GDCM would allocate (and zero) the claimed length, up to 4 GB, before padding it.
    if (s.pixelDataSeen && s.pixelDataLength != 0xffffffffu && s.pixelDataLength > s.pixelDataRemaining)
      return makeError(ErrorCode::InvalidFile, "'" + s.path + "': Pixel Data claims " + std::to_string(s.pixelDataLength) +
                                                   " bytes but the file has " + std::to_string(s.pixelDataRemaining) +
                                                   " after its header (truncated or corrupt)");
  }
  const uint64_t expected = uint64_t(s.rows) * uint64_t(s.columns) * uint64_t(s.bitsAllocated / 8);
  gdcm::ImageReader reader;
  reader.SetFileName(s.path.c_str());
  if (!reader.Read())
    return makeError(ErrorCode::InvalidFile, "'" + s.path + "': GDCM cannot read the pixel data (truncated or corrupt file)");
  const gdcm::DataSet& ds = reader.GetFile().GetDataSet();
  const gdcm::Tag pixelTag(0x7fe0, 0x0010);
  if (!ds.FindDataElement(pixelTag))
    return makeError(ErrorCode::InvalidFile, "'" + s.path + "': no Pixel Data element");
  const gdcm::DataElement& pixelData = ds.GetDataElement(pixelTag);
  if (const gdcm::ByteValue* bv = pixelData.GetByteValue()) {
    // Uncompressed: the element's real length must cover what Rows x Columns claim.
    if (uint64_t(bv->GetLength()) < expected)
      return makeError(ErrorCode::InvalidFile, "'" + s.path + "': pixel data has " + std::to_string(bv->GetLength()) +
                                                   " bytes but " + std::to_string(s.rows) + " x " + std::to_string(s.columns) +
                                                   " x " + std::to_string(s.bitsAllocated / 8) + " = " +
                                                   std::to_string(expected) + " are needed (truncated file?)");
  }
  const gdcm::Image& image = reader.GetImage();
  if (uint64_t(image.GetBufferLength()) != expected)
    return makeError(ErrorCode::InvalidFile, "'" + s.path + "': decoded pixel buffer has " +
                                                 std::to_string(image.GetBufferLength()) + " bytes, expected " +
                                                 std::to_string(expected));
  std::vector<char> pixels(static_cast<size_t>(expected));
  if (!image.GetBuffer(pixels.data()))
    return makeError(ErrorCode::InvalidFile, "'" + s.path + "': GDCM cannot decode the pixel data (truncated or corrupt)");
  return pixels;
}

Result<Volume> assemble(const std::string& folder, std::vector<SliceHeader> slices) {
  AF_ASSIGN(const SeriesLayout layout, planSeriesLayout(folder, slices));
  if (layout.rescaleDiffers)
    note("'" + folder + "': rescale slope/intercept differ between slices; converting to float32 physical values");
  auto created = Volume::create(layout.dims, layout.type, layout.worldFromVoxel, layout.rescaleSlope, layout.rescaleIntercept);
  if (!created.ok()) return created.error().withContext("'" + folder + "'");
  Volume volume = std::move(created).value();
  for (size_t k = 0; k < slices.size(); ++k) {
    AF_ASSIGN(const std::vector<char> pixels, readSlicePixels(slices[k]));
    storeSlice(pixels, slices[k], layout.rescaleDiffers, layout.widen8, volume, int64_t(k));
  }
  return volume;
}

Result<Volume> readSeriesUnchecked(const std::string& folder, const std::string& seriesUid) {
  AF_ASSIGN(const std::vector<std::string> files, listFiles(folder));
  std::map<std::string, std::vector<SliceHeader>> bySeries;
  std::vector<std::string> skipped;
  for (const std::string& path : files) {
    std::string whyNot;
    parsing(path);
    AF_TRY(checkInjectedReadFault(path));
    const DicomElementWalk walk = walkDicomFile(path);
    if (!walk.lengthsFit) return makeError(ErrorCode::InvalidFile, "'" + path + "': " + walk.whyNot);
    AF_ASSIGN(auto header, readSliceHeader(path, whyNot));
    if (!header) {
      note("DICOM series '" + folder + "': skipping '" + fileName(path) + "': " + whyNot);
      skipped.push_back(fileName(path) + " (" + whyNot + ")");
      continue;
    }
    header->pixelDataSeen = walk.pixelDataFound;
    header->pixelDataLength = walk.pixelDataLength;
    header->pixelDataRemaining = walk.pixelDataRemaining;
    bySeries[header->seriesUid].push_back(*header);
  }
  if (bySeries.empty()) {
    std::string detail = files.empty() ? "the folder holds no files" : std::to_string(files.size()) + " files skipped: ";
    for (size_t i = 0; i < skipped.size() && i < 5; ++i) detail += (i ? ", " : "") + skipped[i];
    if (skipped.size() > 5) detail += ", ...";
    return seriesError(folder, "no DICOM image files (" + detail + ")");
  }
  if (!seriesUid.empty()) {
    auto it = bySeries.find(seriesUid);
    if (it == bySeries.end()) return seriesError(folder, "no slices of series " + seriesUid);
    return assemble(folder, std::move(it->second));
  }
  if (bySeries.size() > 1) {
    std::string list;
    for (const auto& [uid, slices] : bySeries)
      list += (list.empty() ? "" : ", ") + uid + " (" + std::to_string(slices.size()) + " files)";
    return seriesError(folder, std::to_string(bySeries.size()) + " DICOM series in one folder: " + list +
                                   "; select one by SeriesInstanceUID or give one of its files");
  }
  return assemble(folder, std::move(bySeries.begin()->second));
}

// GDCM reports parse problems on stderr and can throw from deep inside its parsers; both are
// turned into Result errors here. Its tracing is global, so it stays quiet for the whole call.
template <typename F>
Result<Volume> guarded(const std::string& what, F&& body) {
  gdcm::Trace::SetWarning(false);
  gdcm::Trace::SetError(false);
  gdcm::Trace::SetDebug(false);
  try {
    return body();
  } catch (const std::bad_alloc&) {
    return makeError(ErrorCode::InvalidFile, "'" + what + "': DICOM parsing needed more memory than the files can hold "
                                             "(a length field claims more than the file has?)");
  } catch (const std::exception& e) {
    return makeError(ErrorCode::InvalidFile, "'" + what + "': DICOM parsing failed: " + e.what());
  } catch (...) {
    return makeError(ErrorCode::InvalidFile, "'" + what + "': DICOM parsing failed (unknown exception)");
  }
}

// --- Running the parse in a child process ---------------------------------------------------
// Debian's GDCM keeps its assert()s: a malformed file can abort() deep inside it (for example
// gdcmFileMetaInformation.cxx `is.good()`), killing the whole application. So the parse runs in
// a forked child (io/subprocess.h) that answers in the messages of io/parser_protocol.h, which
// the parent decodes and checks before it allocates. The price: one fork per series read (page
// tables of the caller are copied; a few ms even for a large process) and, briefly, the volume
// twice in memory (child and parent).

void sendResult(ChildChannel& channel, const Result<Volume>& result) {
  if (!result.ok()) {
    channel.send('E', errorPayload(result.error()));
    return;
  }
  const Volume& v = result.value();
  if (channel.send('V', volumeHeaderPayload(v))) channel.send('B', v.bytes().data(), v.bytes().size());
}

std::string signalText(int sig) {
  const char* name = ::strsignal(sig);
  return std::to_string(sig) + (name ? std::string(", ") + name : std::string());
}

// The child's memory budget: the volume (at most the files' pixel bytes, twice when converted to
// float32, and compressed slices decode to more than they take on disk) plus GDCM's own
// working memory. 16 x the folder's bytes + 256 MiB covers lossless and typical lossy ratios.
uint64_t childMemoryBudget(const std::string& folder) {
  uint64_t bytes = 0;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    std::error_code e2;
    if (entry.is_regular_file(e2)) bytes += entry.file_size(e2);
  }
  return (uint64_t(256) << 20) + 16 * bytes;
}

template <typename F>
Result<Volume> isolated(const std::string& what, const std::string& folder, F&& body) {
  auto started = ChildProcess::start(
      [&](ChildChannel& channel) {
        gChannel = &channel;
        sendResult(channel, guarded(what, body));
        gChannel = nullptr;
      },
      childMemoryBudget(folder));
  if (!started.ok()) return started.error().withContext("'" + what + "'");
  ChildProcess child = std::move(started).value();
  ParserAnswer parsed = readParserAnswer(child, what, [](const std::string& line) { logInfo(line); });
  std::optional<Result<Volume>>& answer = parsed.answer;
  const std::optional<Error>& protocolError = parsed.protocolError;
  const std::string& lastFile = parsed.lastFile;
  const ChildExit exit = child.finish(protocolError.has_value());
  if (exit.timedOut)
    return malformedDicom(what, "parser stopped responding for " + std::to_string(kChildSilenceLimitMs / 1000) +
                                 " s on '" + lastFile + "' and was stopped");
  // A SIGKILL after a protocol error is our own; any other signal is the parser dying.
  if (exit.signaled && !(protocolError && exit.signal == SIGKILL))
    return malformedDicom(what, "parser aborted (signal " + signalText(exit.signal) + ") on '" + lastFile + "'");
  if (protocolError) return protocolError->message.find("'" + what + "'") == std::string::npos
                                ? protocolError->withContext("'" + what + "'") : *protocolError;
  if (!answer || exit.exitCode != 0)
    return malformedDicom(what, "parser process exited with status " + std::to_string(exit.exitCode) +
                                 " without an answer on '" + lastFile + "'");
  return std::move(*answer);
}

}  // namespace

Result<Volume> readDicomSeries(const std::string& folder, const std::string& seriesUid) {
  return isolated(folder, folder, [&] { return readSeriesUnchecked(folder, seriesUid); });
}

Result<Volume> readDicomSeriesOfFile(const std::string& file) {
  const fs::path parentFolder = fs::path(file).parent_path();
  return isolated(file, parentFolder.empty() ? std::string(".") : parentFolder.string(), [&]() -> Result<Volume> {
    if (!isRegularFile(file)) return makeError(ErrorCode::IoError, "'" + file + "': file does not exist");
    std::string whyNot;
    parsing(file);
    AF_TRY(checkInjectedReadFault(file));
    const DicomElementWalk walk = walkDicomFile(file);
    if (!walk.lengthsFit) return makeError(ErrorCode::InvalidFile, "'" + file + "': " + walk.whyNot);
    AF_ASSIGN(auto header, readSliceHeader(file, whyNot));
    if (!header) return makeError(ErrorCode::InvalidFile, "'" + file + "': not a DICOM image (" + whyNot + ")");
    const fs::path parent = fs::path(file).parent_path();
    auto volume = readSeriesUnchecked(parent.empty() ? "." : parent.string(), header->seriesUid);
    if (!volume.ok()) return volume.error().withContext("reading the series of '" + file + "'");
    return volume;
  });
}

}  // namespace af::io
