#include "unit/io/dicom_synth.h"

#include <gdcmDataSet.h>
#include <gdcmFile.h>
#include <gdcmTransferSyntax.h>
#include <gdcmWriter.h>

#include <cstdio>
#include <filesystem>

namespace af::test {

namespace {

std::string ds(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

void putString(gdcm::DataSet& set, uint16_t g, uint16_t e, gdcm::VR vr, std::string value) {
  if (value.size() % 2) value += (vr == gdcm::VR::UI ? '\0' : ' ');  // DICOM values have even length
  gdcm::DataElement de(gdcm::Tag(g, e));
  de.SetVR(vr);
  de.SetByteValue(value.data(), uint32_t(value.size()));
  set.Replace(de);
}

void putUS(gdcm::DataSet& set, uint16_t g, uint16_t e, uint16_t value) {
  const char bytes[2] = {char(value & 0xff), char(value >> 8)};
  gdcm::DataElement de(gdcm::Tag(g, e));
  de.SetVR(gdcm::VR::US);
  de.SetByteValue(bytes, 2);
  set.Replace(de);
}

}  // namespace

int32_t rampValue(int c, int r, int instance) { return 100 * instance + 10 * r + c; }

Status writeSynthSlice(const SynthSlice& s, const std::string& path) {
  gdcm::Writer writer;
  gdcm::File& file = writer.GetFile();
  gdcm::DataSet& set = file.GetDataSet();
  const std::string instanceUid = s.seriesUid + "." + std::to_string(s.instanceNumber);
  putString(set, 0x0008, 0x0016, gdcm::VR::UI, "1.2.840.10008.5.1.4.1.1.4");  // MR Image Storage
  putString(set, 0x0008, 0x0018, gdcm::VR::UI, instanceUid);
  putString(set, 0x0008, 0x0060, gdcm::VR::CS, "MR");
  putString(set, 0x0010, 0x0010, gdcm::VR::PN, "Synthetic^Phantom");
  putString(set, 0x0018, 0x0050, gdcm::VR::DS, ds(s.sliceThicknessMm));
  putString(set, 0x0020, 0x000d, gdcm::VR::UI, "1.2.826.0.1.3680043.10.1001");
  putString(set, 0x0020, 0x000e, gdcm::VR::UI, s.seriesUid);
  putString(set, 0x0020, 0x0013, gdcm::VR::IS, std::to_string(s.instanceNumber));
  if (!s.omitPosition)
    putString(set, 0x0020, 0x0032, gdcm::VR::DS,
              ds(s.positionLps.x) + "\\" + ds(s.positionLps.y) + "\\" + ds(s.positionLps.z));
  const Vec3& a = s.rowDirection;
  const Vec3& b = s.columnDirection;
  putString(set, 0x0020, 0x0037, gdcm::VR::DS,
            ds(a.x) + "\\" + ds(a.y) + "\\" + ds(a.z) + "\\" + ds(b.x) + "\\" + ds(b.y) + "\\" + ds(b.z));
  putUS(set, 0x0028, 0x0002, 1);
  putString(set, 0x0028, 0x0004, gdcm::VR::CS, "MONOCHROME2");
  putUS(set, 0x0028, 0x0010, uint16_t(s.rows));
  putUS(set, 0x0028, 0x0011, uint16_t(s.columns));
  putString(set, 0x0028, 0x0030, gdcm::VR::DS, ds(s.rowSpacingMm) + "\\" + ds(s.columnSpacingMm));
  putUS(set, 0x0028, 0x0100, uint16_t(s.bitsAllocated));
  putUS(set, 0x0028, 0x0101, uint16_t(s.bitsAllocated));
  putUS(set, 0x0028, 0x0102, uint16_t(s.bitsAllocated - 1));
  putUS(set, 0x0028, 0x0103, uint16_t(s.pixelRepresentation));
  if (s.writeRescale) {
    putString(set, 0x0028, 0x1052, gdcm::VR::DS, ds(s.rescaleIntercept));
    putString(set, 0x0028, 0x1053, gdcm::VR::DS, ds(s.rescaleSlope));
  }

  const size_t count = s.pixelDataBytes >= 0 ? 0 : size_t(s.rows) * size_t(s.columns);
  const size_t bytesPer = size_t(s.bitsAllocated / 8);
  std::vector<char> bytes(s.pixelDataBytes >= 0 ? size_t(s.pixelDataBytes) : count * bytesPer);
  for (size_t p = 0; p < count; ++p) {
    const int32_t v = s.pixels.empty() ? rampValue(int(p % size_t(s.columns)), int(p / size_t(s.columns)), s.instanceNumber)
                                       : s.pixels[p];
    bytes[p * bytesPer] = char(v & 0xff);
    if (bytesPer == 2) bytes[p * bytesPer + 1] = char((v >> 8) & 0xff);
  }
  gdcm::DataElement pixelData(gdcm::Tag(0x7fe0, 0x0010));
  pixelData.SetVR(s.bitsAllocated == 8 ? gdcm::VR::OB : gdcm::VR::OW);
  pixelData.SetByteValue(bytes.data(), uint32_t(bytes.size()));
  set.Replace(pixelData);

  file.GetHeader().SetDataSetTransferSyntax(gdcm::TransferSyntax::ExplicitVRLittleEndian);
  writer.SetFileName(path.c_str());
  if (!writer.Write()) return makeError(ErrorCode::IoError, "cannot write synthetic DICOM '" + path + "'");
  if (s.truncateBytes > 0) {
    std::error_code ec;
    const auto size = std::filesystem::file_size(path, ec);
    if (ec || size <= s.truncateBytes) return makeError(ErrorCode::IoError, "cannot truncate '" + path + "'");
    std::filesystem::resize_file(path, size - s.truncateBytes, ec);
    if (ec) return makeError(ErrorCode::IoError, "cannot truncate '" + path + "'");
  }
  return {};
}

Status writeSynthSeries(const std::string& folder, int count, double stepMm, const SynthSlice& base) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  const Vec3 normal = glm::normalize(glm::cross(base.rowDirection, base.columnDirection));
  for (int k = 0; k < count; ++k) {
    SynthSlice s = base;
    s.instanceNumber = k + 1;
    s.positionLps = base.positionLps + double(k) * stepMm * normal;
    // File names run in a different order from the positions: reversed and rotated.
    const int nameIndex = (count - 1 - k + count / 2) % count;
    char name[32];
    std::snprintf(name, sizeof name, "slice_%02d.dcm", nameIndex);
    AF_TRY(writeSynthSlice(s, folder + "/" + name));
  }
  return {};
}

}  // namespace af::test
