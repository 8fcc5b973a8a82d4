#include "io/dicom_element_walk.h"

#include <algorithm>
#include <cstdio>
#include <cstring>

namespace af::io {

namespace {
uint16_t rd16(const std::vector<uint8_t>& b, size_t at) { return uint16_t(b[at] | (b[at + 1] << 8)); }
uint32_t rd32(const std::vector<uint8_t>& b, size_t at) {
  return uint32_t(b[at]) | (uint32_t(b[at + 1]) << 8) | (uint32_t(b[at + 2]) << 16) | (uint32_t(b[at + 3]) << 24);
}
}  // namespace

DicomElementWalk walkDicomElements(const std::vector<uint8_t>& b, uint64_t fileBytes) {
  DicomElementWalk w;
  fileBytes = std::max<uint64_t>(fileBytes, b.size());
  if (b.size() < 132 || std::memcmp(&b[128], "DICM", 4) != 0) return w;
  size_t at = 132;
  auto isUpper = [](uint8_t c) { return c >= 'A' && c <= 'Z'; };
  // The VRs with a 2-byte length; every other VR, unknown ones included (as GDCM reads them),
  // has 2 reserved bytes and a 4-byte length.
  auto longForm = [](uint8_t a, uint8_t c) {
    static const char* kShort[] = {"AE", "AS", "AT", "CS", "DA", "DS", "DT", "FL", "FD", "IS", "LO",
                                   "LT", "PN", "SH", "SL", "SS", "ST", "TM", "UI", "UL", "US"};
    for (const char* l : kShort)
      if (a == uint8_t(l[0]) && c == uint8_t(l[1])) return false;
    return true;
  };
  bool explicitVr = b.size() >= at + 6 && isUpper(b[at + 4]) && isUpper(b[at + 5]);
  bool inMeta = true;
  std::string transferSyntax;
  while (at + 8 <= b.size()) {
    const uint16_t group = rd16(b, at), element = rd16(b, at + 2);
    if (inMeta && group != 0x0002) {
      inMeta = false;
      // Big endian or deflated data sets are not walked; implicit VR little endian is "1.2.840.10008.1.2".
      if (transferSyntax.rfind("1.2.840.10008.1.2.2", 0) == 0 || transferSyntax.rfind("1.2.840.10008.1.2.1.99", 0) == 0)
        return w;
      if (!transferSyntax.empty()) explicitVr = transferSyntax != "1.2.840.10008.1.2";
    }
    if (group == 0xfffe) {  // item and delimiters: tag + 4-byte length, contents are elements
      at += 8;
      continue;
    }
    uint64_t length = 0;
    size_t header = 8;
    bool sequence = false;
    if (explicitVr || inMeta) {
      const uint8_t v0 = b[at + 4], v1 = b[at + 5];
      if (!isUpper(v0) || !isUpper(v1)) return w;  // not what this walk understands
      if (longForm(v0, v1)) {
        if (at + 12 > b.size()) return w;
        length = rd32(b, at + 8);
        header = 12;
      } else {
        length = rd16(b, at + 6);
      }
      sequence = v0 == 'S' && v1 == 'Q';
    } else {
      length = rd32(b, at + 4);
    }
    if ((length == 0xffffffffu || sequence) && !(group == 0x7fe0 && element == 0x0010)) {  // walk inside it
      at += header;
      continue;
    }
    if (group == 0x7fe0 && element == 0x0010) {  // checked against Rows x Columns later
      w.pixelDataFound = true;
      w.pixelDataLength = length;
      w.pixelDataRemaining = fileBytes - std::min<uint64_t>(fileBytes, at + header);
      return w;
    }
    if (uint64_t(at) + header + length > fileBytes) {
      char tag[16];
      std::snprintf(tag, sizeof tag, "(%04x,%04x)", group, element);
      w.lengthsFit = false;
      w.whyNot = "corrupt DICOM: element " + std::string(tag) + " claims " + std::to_string(length) +
                 " bytes but the file has " + std::to_string(fileBytes - std::min<uint64_t>(fileBytes, at + header)) + " left";
      return w;
    }
    if (inMeta && group == 0x0002 && element == 0x0010) {
      transferSyntax.assign(reinterpret_cast<const char*>(b.data() + at + header),
                            size_t(std::min<uint64_t>(length, b.size() - at - header)));
      while (!transferSyntax.empty() && (transferSyntax.back() == '\0' || transferSyntax.back() == ' ')) transferSyntax.pop_back();
    }
    at += header + size_t(length);
  }
  return w;
}

DicomElementWalk walkDicomFile(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return {};
  std::fseek(f, 0, SEEK_END);
  const long end = std::ftell(f);
  std::fseek(f, 0, SEEK_SET);
  if (end <= 0) {
    std::fclose(f);
    return {};
  }
  const uint64_t fileBytes = uint64_t(end);
  std::vector<uint8_t> head(size_t(std::min<uint64_t>(fileBytes, uint64_t(16) << 20)));
  head.resize(std::fread(head.data(), 1, head.size(), f));
  std::fclose(f);
  return walkDicomElements(head, fileBytes);
}

}  // namespace af::io
