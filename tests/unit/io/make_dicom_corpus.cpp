// Regenerates the DICOM part of tests/data/bad (8x8-pixel synthetic slices, a few KB each).
// Built as the `make_dicom_corpus` target, run by hand: make_dicom_corpus tests/data/bad
// The tests read the committed files; they never run this tool. See tests/data/README.md.
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "unit/io/dicom_synth.h"

namespace fs = std::filesystem;
using af::test::SynthSlice;

namespace {

bool ok(const af::Status& s) {
  if (!s.ok()) std::fprintf(stderr, "make_dicom_corpus: %s\n", s.error().message.c_str());
  return s.ok();
}

std::string fresh(const fs::path& out, const std::string& name) {
  fs::remove_all(out / name);
  fs::create_directories(out / name);
  return (out / name).string();
}

bool slicesAt(const std::string& folder, const std::vector<double>& zMm, SynthSlice base) {
  for (size_t k = 0; k < zMm.size(); ++k) {
    SynthSlice s = base;
    s.instanceNumber = int(k + 1);
    s.positionLps = af::Vec3(-2.0, -3.0, zMm[k]);
    if (!ok(af::test::writeSynthSlice(s, folder + "/IM" + std::to_string(k + 1) + ".dcm"))) return false;
  }
  return true;
}

void writeText(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_dicom_corpus OUT_DIR\n");
    return 2;
  }
  const fs::path out(argv[1]);
  fs::create_directories(out);
  SynthSlice base;
  bool good = true;

  {  // two SeriesInstanceUIDs in one folder
    const std::string f = fresh(out, "dicom_mixed_series");
    SynthSlice a = base, b = base;
    b.seriesUid = "1.2.826.0.1.3680043.10.1001.2";
    good = good && ok(af::test::writeSynthSeries(f, 3, 2.5, a));
    for (int k = 0; k < 2; ++k) {
      b.instanceNumber = k + 1;
      b.positionLps = af::Vec3(0.0, 0.0, 2.5 * k);
      good = good && ok(af::test::writeSynthSlice(b, f + "/other_" + std::to_string(k) + ".dcm"));
    }
  }
  good = good && slicesAt(fresh(out, "dicom_missing_slice"), {0.0, 2.5, 5.0, 10.0, 12.5}, base);
  good = good && slicesAt(fresh(out, "dicom_duplicate_position"), {0.0, 2.5, 2.5, 5.0}, base);
  {
    const std::string f = fresh(out, "dicom_inconsistent_rows");
    good = good && slicesAt(f, {0.0, 2.5}, base);
    SynthSlice odd = base;
    odd.rows = 6;
    odd.instanceNumber = 3;
    odd.positionLps = af::Vec3(-2.0, -3.0, 5.0);
    good = good && ok(af::test::writeSynthSlice(odd, f + "/IM3.dcm"));
  }
  {
    const std::string f = fresh(out, "dicom_inconsistent_spacing");
    good = good && slicesAt(f, {0.0, 2.5}, base);
    SynthSlice odd = base;
    odd.columnSpacingMm = 0.8;
    odd.instanceNumber = 3;
    odd.positionLps = af::Vec3(-2.0, -3.0, 5.0);
    good = good && ok(af::test::writeSynthSlice(odd, f + "/IM3.dcm"));
  }
  {
    const std::string f = fresh(out, "dicom_truncated_pixels");
    good = good && slicesAt(f, {0.0, 2.5}, base);
    SynthSlice cut = base;
    cut.instanceNumber = 3;
    cut.positionLps = af::Vec3(-2.0, -3.0, 5.0);
    cut.truncateBytes = 40;
    good = good && ok(af::test::writeSynthSlice(cut, f + "/IM3.dcm"));
  }
  {
    const std::string f = fresh(out, "dicom_missing_position");
    good = good && slicesAt(f, {0.0, 2.5}, base);
    SynthSlice none = base;
    none.instanceNumber = 3;
    none.omitPosition = true;
    good = good && ok(af::test::writeSynthSlice(none, f + "/IM3.dcm"));
  }
  {  // Rows x Columns claim 65535 x 65535 x 2 bytes (8 GiB) in a file of a few hundred bytes
    const std::string f = fresh(out, "dicom_claims_huge_rows");
    SynthSlice huge = base;
    huge.rows = 65535;
    huge.columns = 65535;
    huge.pixelDataBytes = 128;
    good = good && slicesAt(f, {0.0, 2.5}, huge);
  }
  {  // git keeps no empty folders: a hidden placeholder, which the scanner ignores
    const std::string f = fresh(out, "dicom_empty");
    writeText(fs::path(f) / ".gitkeep", "");
  }
  {
    const std::string f = fresh(out, "dicom_non_dicom_only");
    writeText(fs::path(f) / "notes.txt", "scanner export log\n");
    writeText(fs::path(f) / "image.png", "\x89PNG\r\n\x1a\nnot really a png");
    writeText(fs::path(f) / "IM0001", std::string(200, 'x'));
  }
  {  // single files handed to readVolume as .dcm
    SynthSlice cut = base;
    cut.truncateBytes = 60;
    fs::create_directories(out / "dicom_single_file_truncated");
    good = good && ok(af::test::writeSynthSlice(cut, (out / "dicom_single_file_truncated" / "IM1.dcm").string()));
    writeText(out / "not_dicom.dcm", "this is a text file with a .dcm name\n");
  }
  return good ? 0 : 1;
}
