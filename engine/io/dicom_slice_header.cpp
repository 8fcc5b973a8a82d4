#include "io/dicom_slice_header.h"

#include <gdcmReader.h>
#include <gdcmStringFilter.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <set>
#include <vector>

#include "io/file_util.h"

namespace af::io {

namespace {

Error headerError(const std::string& path, const std::string& problem) {
  return makeError(ErrorCode::InvalidFile, "'" + path + "': " + problem);
}

std::string trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

// A decimal string (DS/IS) split on '\'; fails unless every part is a whole finite number.
bool parseNumbers(const std::string& text, std::vector<double>& out) {
  out.clear();
  size_t start = 0;
  while (true) {
    const size_t end = text.find('\\', start);
    const std::string part = trim(text.substr(start, end == std::string::npos ? std::string::npos : end - start));
    if (part.empty()) return false;
    char* stop = nullptr;
    errno = 0;
    const double v = std::strtod(part.c_str(), &stop);
    if (stop != part.c_str() + part.size() || errno == ERANGE || !std::isfinite(v)) return false;
    out.push_back(v);
    if (end == std::string::npos) return true;
    start = end + 1;
  }
}

class TagReader {
 public:
  TagReader(const gdcm::File& file, const std::string& path) : file_(file), path_(path) { filter_.SetFile(file); }

  bool has(uint16_t group, uint16_t element) const {
    const gdcm::Tag tag(group, element);
    return file_.GetDataSet().FindDataElement(tag) && !file_.GetDataSet().GetDataElement(tag).IsEmpty();
  }
  std::string text(uint16_t group, uint16_t element) {
    return has(group, element) ? trim(filter_.ToString(gdcm::Tag(group, element))) : std::string();
  }
  // Exactly `count` numbers from a required tag, or an error naming the tag.
  Result<std::vector<double>> numbers(uint16_t group, uint16_t element, const char* name, size_t count) {
    if (!has(group, element)) return headerError(path_, std::string(name) + " " + tagText(group, element) + " is missing");
    std::vector<double> v;
    const std::string t = text(group, element);
    if (!parseNumbers(t, v) || v.size() != count)
      return headerError(path_, std::string(name) + " is \"" + t + "\" (expected " + std::to_string(count) + " numbers)");
    return v;
  }
  // An optional single number: `fallback` when absent, an error when present but malformed.
  Result<double> optionalNumber(uint16_t group, uint16_t element, const char* name, double fallback) {
    if (!has(group, element)) return fallback;
    AF_ASSIGN(const std::vector<double> v, numbers(group, element, name, 1));
    return v[0];
  }

 private:
  static std::string tagText(uint16_t g, uint16_t e) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "(%04x,%04x)", g, e);
    return buf;
  }
  const gdcm::File& file_;
  std::string path_;
  gdcm::StringFilter filter_;
};

bool isUnitVector(const Vec3& v) { return std::abs(glm::length(v) - 1.0) < 1e-3; }

uint16_t le16(const std::vector<uint8_t>& b, size_t at) { return uint16_t(b[at] | (b[at + 1] << 8)); }
uint32_t le32(const std::vector<uint8_t>& b, size_t at) {
  return uint32_t(b[at]) | (uint32_t(b[at + 1]) << 8) | (uint32_t(b[at + 2]) << 16) | (uint32_t(b[at + 3]) << 24);
}

// Debian builds GDCM with assertions on, and its File Meta Information reader asserts (aborting
// the process) instead of failing when a group 0002 element is cut off or malformed. So that
// group is walked here first, and a file whose meta header would trip GDCM is refused.
bool fileMetaLooksSafe(const std::string& path, std::string& whyNot) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) {
    whyNot = "cannot open";
    return false;
  }
  std::vector<uint8_t> b(64 * 1024);
  b.resize(std::fread(b.data(), 1, b.size(), f));
  std::fclose(f);
  size_t at = 0;
  if (b.size() >= 132 && std::memcmp(&b[128], "DICM", 4) == 0) at = 132;
  if (b.size() < at + 8 || le16(b, at) != 0x0002) return true;  // no meta group: GDCM's other paths
  const std::string corrupt = "corrupt DICOM file meta information (group 0002)";
  while (at + 2 <= b.size() && le16(b, at) == 0x0002) {
    if (at + 8 > b.size()) {
      whyNot = corrupt;
      return false;
    }
    const char vr[2] = {char(b[at + 4]), char(b[at + 5])};
    if (vr[0] < 'A' || vr[0] > 'Z' || vr[1] < 'A' || vr[1] > 'Z') {
      whyNot = corrupt;
      return false;
    }
    static const char* kLong[] = {"OB", "OD", "OF", "OL", "OV", "OW", "SQ", "SV", "UC", "UN", "UR", "UT", "UV"};
    bool longForm = false;
    for (const char* l : kLong) longForm = longForm || (vr[0] == l[0] && vr[1] == l[1]);
    uint64_t length = 0, headerBytes = 8;
    if (longForm) {
      if (at + 12 > b.size()) {
        whyNot = corrupt;
        return false;
      }
      length = le32(b, at + 8);
      headerBytes = 12;
    } else {
      length = le16(b, at + 6);
    }
    if ((vr[0] == 'S' && vr[1] == 'Q') || length == 0xffffffffu || at + headerBytes + length > b.size()) {
      whyNot = corrupt;
      return false;
    }
    at += size_t(headerBytes + length);
  }
  if (at + 4 > b.size()) {  // GDCM asserts if it cannot read the next tag
    whyNot = "DICOM file ends inside its file meta information";
    return false;
  }
  return true;
}

}  // namespace

Result<std::optional<SliceHeader>> readSliceHeader(const std::string& path, std::string& whyNot) {
  if (!fileMetaLooksSafe(path, whyNot)) return std::optional<SliceHeader>();
  gdcm::Reader reader;
  reader.SetFileName(path.c_str());
  // Stop at the pixel data without reading it (a skipped tag is not loaded): headers of a whole
  // series stay cheap to scan, and the stream position tells where the pixel values begin.
  // (ReadUpToTag without the skip set reads the pixel data element too.)
  const gdcm::Tag pixelTag(0x7fe0, 0x0010);
  if (!reader.ReadUpToTag(pixelTag, std::set<gdcm::Tag>{pixelTag})) {
    whyNot = "not a DICOM file";
    return std::optional<SliceHeader>();
  }
  const gdcm::File& file = reader.GetFile();
  TagReader tags(file, path);
  if (!tags.has(0x0028, 0x0010) || !tags.has(0x0028, 0x0011)) {
    whyNot = "DICOM without an image (no Rows or Columns)";
    return std::optional<SliceHeader>();
  }

  SliceHeader s;
  s.path = path;
  s.seriesUid = tags.text(0x0020, 0x000e);
  if (s.seriesUid.empty()) {
    // Some anonymisers drop SeriesInstanceUID (the shared MR series has none); the study UID
    // plus SeriesNumber is then the best identity left, and is labelled as such in messages.
    const std::string number = tags.text(0x0020, 0x0011);
    s.seriesUid = "no-uid:" + tags.text(0x0020, 0x000d) + ":" + (number.empty() ? "?" : number);
  }
  AF_ASSIGN(const auto rows, tags.numbers(0x0028, 0x0010, "Rows", 1));
  AF_ASSIGN(const auto columns, tags.numbers(0x0028, 0x0011, "Columns", 1));
  s.rows = int64_t(rows[0]);
  s.columns = int64_t(columns[0]);
  if (s.rows < 1 || s.columns < 1 || s.rows > 65535 || s.columns > 65535)
    return headerError(path, "Rows x Columns is " + std::to_string(s.rows) + " x " + std::to_string(s.columns));

  AF_ASSIGN(const double samples, tags.optionalNumber(0x0028, 0x0002, "SamplesPerPixel", 1.0));
  if (samples != 1.0)
    return makeError(ErrorCode::Unsupported, "'" + path + "': " + formatNumber(samples) +
                                                 " samples per pixel (colour) is not supported");
  AF_ASSIGN(const double frames, tags.optionalNumber(0x0028, 0x0008, "NumberOfFrames", 1.0));
  if (frames != 1.0)
    return makeError(ErrorCode::Unsupported, "'" + path + "': multi-frame DICOM (" + formatNumber(frames) +
                                                 " frames) is not supported");
  AF_ASSIGN(const auto bits, tags.numbers(0x0028, 0x0100, "BitsAllocated", 1));
  AF_ASSIGN(const double representation, tags.optionalNumber(0x0028, 0x0103, "PixelRepresentation", 0.0));
  s.bitsAllocated = int(bits[0]);
  s.pixelRepresentation = int(representation);
  if ((s.bitsAllocated != 8 && s.bitsAllocated != 16) || (s.pixelRepresentation != 0 && s.pixelRepresentation != 1))
    return makeError(ErrorCode::Unsupported, "'" + path + "': BitsAllocated " + std::to_string(s.bitsAllocated) +
                                                 " / PixelRepresentation " + std::to_string(s.pixelRepresentation) +
                                                 " is not supported (8- or 16-bit, signed or unsigned)");

  AF_ASSIGN(const auto spacing, tags.numbers(0x0028, 0x0030, "PixelSpacing", 2));
  s.rowSpacingMm = spacing[0];
  s.columnSpacingMm = spacing[1];
  if (!(s.rowSpacingMm > 0.0) || !(s.columnSpacingMm > 0.0))
    return headerError(path, "PixelSpacing " + formatNumber(spacing[0]) + "\\" + formatNumber(spacing[1]) + " must be > 0");
  AF_ASSIGN(const auto iop, tags.numbers(0x0020, 0x0037, "ImageOrientationPatient", 6));
  s.rowDirection = Vec3(iop[0], iop[1], iop[2]);
  s.columnDirection = Vec3(iop[3], iop[4], iop[5]);
  if (!isUnitVector(s.rowDirection) || !isUnitVector(s.columnDirection) ||
      std::abs(glm::dot(s.rowDirection, s.columnDirection)) > 1e-3)
    return headerError(path, "ImageOrientationPatient does not hold two orthogonal unit vectors");
  // Normalise away the few-digit rounding of DS strings so the matrix is orthonormal.
  s.rowDirection = glm::normalize(s.rowDirection);
  s.columnDirection = glm::normalize(s.columnDirection - glm::dot(s.columnDirection, s.rowDirection) * s.rowDirection);
  AF_ASSIGN(const auto ipp, tags.numbers(0x0020, 0x0032, "ImagePositionPatient", 3));
  s.positionLps = Vec3(ipp[0], ipp[1], ipp[2]);

  AF_ASSIGN(s.rescaleSlope, tags.optionalNumber(0x0028, 0x1053, "RescaleSlope", 1.0));
  AF_ASSIGN(s.rescaleIntercept, tags.optionalNumber(0x0028, 0x1052, "RescaleIntercept", 0.0));
  if (s.rescaleSlope == 0.0) return headerError(path, "RescaleSlope is 0");
  AF_ASSIGN(s.sliceThicknessMm, tags.optionalNumber(0x0018, 0x0050, "SliceThickness", 0.0));
  AF_ASSIGN(s.spacingBetweenSlicesMm, tags.optionalNumber(0x0018, 0x0088, "SpacingBetweenSlices", 0.0));

  // Never trust Rows x Columns further than the file can back them: uncompressed data must
  // fit in the file, and compressed data cannot plausibly expand more than ~1000-fold.
  AF_ASSIGN(const uint64_t fileBytes, fileSizeBytes(path));
  const uint64_t sliceBytes = uint64_t(s.rows) * uint64_t(s.columns) * uint64_t(s.bitsAllocated / 8);
  const bool encapsulated = file.GetHeader().GetDataSetTransferSyntax().IsEncapsulated();
  // GDCM itself accepts a cut-off Pixel Data element ("use file at own risk") and pads it, so
  // the bytes really present after the element's start are counted here.
  const uint64_t pixelStart = std::min<uint64_t>(reader.GetStreamCurrentPosition(), fileBytes);
  if (!encapsulated && sliceBytes > fileBytes - pixelStart)
    return headerError(path, "file has " + std::to_string(fileBytes - pixelStart) + " bytes of pixel data, fewer than the " +
                                 std::to_string(sliceBytes) + " that Rows x Columns x BitsAllocated claim (truncated?)");
  if (encapsulated && sliceBytes > std::max<uint64_t>(uint64_t(64) << 20, 1024 * fileBytes))
    return headerError(path, "compressed file of " + std::to_string(fileBytes) + " bytes claims " +
                                 std::to_string(sliceBytes) + " bytes of pixels");
  return std::optional<SliceHeader>(std::move(s));
}

}  // namespace af::io
