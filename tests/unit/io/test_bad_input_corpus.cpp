// Every entry of tests/data/bad must be refused by readVolume with a Result error (no crash, no
// exception) whose message names the path, quickly, and without allocating what a lying header
// claims. Each entry also has an expected message fragment here, so the corpus and the
// documentation in tests/data/README.md stay in step with what the readers say.
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <map>

#include "io/volume_reader.h"
#include "support/test_paths.h"
#include "unit/io/alloc_probe.h"

using namespace af;
namespace fs = std::filesystem;

namespace {

std::string badDir() { return test::testDataDir() + "/bad"; }

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitizerBuild = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
constexpr bool kSanitizerBuild = true;
#else
constexpr bool kSanitizerBuild = false;
#endif
#else
constexpr bool kSanitizerBuild = false;
#endif

bool needsAddressSpaceCap(const std::string& name) {
  return name == "dicom_gdcm_huge_allocation" || name == "dicom_gdcm_large_allocation";
}

// Entry name -> a fragment its error message must contain.
const std::map<std::string, std::string>& expectedMessages() {
  static const std::map<std::string, std::string> m = {
      {"nifti_header_only.nii", "file ends after 352 bytes but the header needs 352 + 128 bytes"},
      {"nifti_half_data.nii", "file ends after 416 bytes but the header needs 352 + 128"},
      {"nifti_header_cut.nii", "file ends after 200 of the 348 bytes of its NIfTI-1 header"},
      {"nifti_gz_truncated.nii.gz", "of 8192 bytes of voxel data"},
      {"nifti_gz_corrupt.nii.gz", "corrupt compressed data"},
      {"nifti_gz_not_gzip.nii.gz", "corrupt compressed data"},
      // Issue 18: the reader stopped at the last voxel and never reached the gzip trailer.
      {"nifti_gz_crc_mismatch.nii.gz", "do not match the CRC-32 and length in its gzip trailer (zlib: incorrect data check)"},
      {"nifti_gz_length_mismatch.nii.gz", "gzip trailer (zlib: incorrect length check)"},
      {"nifti_gz_trailer_cut.nii.gz", "the file ends before its gzip trailer"},
      {"nifti_dims_exceed_file.nii", "needs 352 + 2000000 bytes"},
      {"nifti_dims_1000_cubed.nii", "needs 352 + 2000000000 bytes"},
      {"nifti_dims_1000_cubed.nii.gz", "file ends after 128 of 2000000000 bytes of voxel data"},
      {"nifti_dim_zero.nii", "dimension 1: 0 is outside the valid range [1, 65535] voxels"},
      {"nifti_dim_negative.nii", "dimension 0: -4 is outside the valid range"},
      {"nifti_dim0_zero.nii", "dim[0] (number of dimensions) is 0"},
      {"nifti_dim0_eight.nii", "dim[0] (number of dimensions) is 8"},
      {"nifti_product_over_2_32.nii", "32767 x 32767 x 32767 voxels exceeds"},
      {"nifti_4d.nii", "dim[4] is 2; only 3-D volumes"},
      {"nifti2_dim_65536.nii", "dimension 0: 65536 is outside the valid range"},
      {"nifti2_dims_60000_cubed.nii", "60000 x 60000 x 60000 voxels exceeds the 2147483648 limit"},
      {"nifti2_product_over_2_64.nii", "dimension 0: 4611686018427387904 is outside the valid range"},
      {"nifti2_dim_negative.nii", "dimension 1: -1 is outside the valid range"},
      {"nifti2_header_only.nii", "needs 544 + 128 bytes"},
      {"nifti2_bad_magic.nii", "NIfTI-2 magic"},
      {"nifti2_vox_offset_negative.nii", "vox_offset is -8"},
      {"nifti_pixdim_nan.nii", "pixdim[1] (voxel spacing) is nan"},
      {"nifti_pixdim_inf.nii", "pixdim[2] (voxel spacing) is inf"},
      {"nifti_pixdim_zero.nii", "pixdim[3] (voxel spacing) is 0"},
      {"nifti_pixdim_negative.nii", "pixdim[1] (voxel spacing) is -1"},
      {"nifti_quatern_nan.nii", "qform quaternion or offset has NaN"},
      {"nifti_sform_singular.nii", "voxel spacing along axis 1: 0 is outside the valid range"},
      {"nifti_scl_slope_nan.nii", "scl_slope is nan"},
      {"nifti_scl_slope_inf.nii", "scl_slope is inf"},
      {"nifti_scl_inter_inf.nii", "scl_inter is -inf"},
      {"nifti_datatype_unknown.nii", "datatype code 999"},
      {"nifti_datatype_complex64.nii", "COMPLEX64 (datatype code 32) is not supported"},
      {"nifti_datatype_rgb24.nii", "RGB24 (datatype code 128) is not supported"},
      {"nifti_vox_offset_past_eof.nii", "needs 1000000 + 128 bytes"},
      {"nifti_vox_offset_negative.nii", "vox_offset is -352"},
      {"nifti_vox_offset_inside_header.nii", "vox_offset is 100"},
      {"nifti_vox_offset_fraction.nii", "vox_offset is 352.5"},
      {"nifti_sizeof_hdr_wrong.nii", "sizeof_hdr is 300"},
      {"nifti_bad_magic.nii", "magic is not \"n+1\""},
      {"nifti_pair_magic.nii", "header/image pair"},
      {"empty.nii", "file is empty"},
      {"empty.nii.gz", "file is empty"},
      {"random_bytes.nii", "not a NIfTI file"},
      {"random_bytes.nii.gz", "not a NIfTI file"},
      {"three_bytes.nii", "file has only 3 bytes"},
      {"unknown_extension.xyz", "unknown volume format"},
      {"raw_voxels_4x4x4_uint16.raw", "need a JSON sidecar"},
      {"raw_orphan.raw", "need a JSON sidecar"},
      {"raw_missing_dims.json", "field \"dims\" is missing"},
      {"raw_missing_file.json", "field \"file\" is missing"},
      {"raw_missing_voxel_type.json", "field \"voxel_type\" is missing"},
      {"raw_missing_spacing.json", "field \"spacing_mm\" is missing"},
      {"raw_dims_wrong_type.json", "field \"dims\" must be an array of 3 integers"},
      {"raw_dims_two_entries.json", "field \"dims\" must be an array of 3 integers"},
      {"raw_dims_float.json", "field \"dims[2]\" must be an integer, not number"},
      {"raw_dims_zero.json", "dims[1]: 0 is outside the valid range [1, 65535] voxels"},
      {"raw_dims_huge.json", "dims[0]: 65536 is outside the valid range [1, 65535] voxels"},
      {"raw_size_mismatch.json", "has 128 bytes but header_bytes 0 + dims 4 x 4 x 5 x 2 bytes (uint16) need 160"},
      {"raw_size_too_small_for_file.json", "need 64"},
      {"raw_unknown_voxel_type.json", "unknown voxel type 'complex128'"},
      {"raw_voxel_type_wrong_type.json", "field \"voxel_type\" must be a string, not number"},
      {"raw_spacing_string.json", "field \"spacing_mm[0]\" must be a number, not string"},
      {"raw_spacing_zero.json", "spacing_mm[1]: 0 is outside the valid range [1e-06, 1000000] mm"},
      {"raw_spacing_negative.json", "spacing_mm[2]: -2 is outside the valid range"},
      {"raw_spacing_two_entries.json", "field \"spacing_mm\" must be an array of 3 numbers, not 2 elements"},
      {"raw_spacing_overflow.json", "not valid JSON"},
      {"raw_byte_order_bad.json", "field \"byte_order\" must be \"little\" or \"big\""},
      {"raw_header_bytes_negative.json", "field \"header_bytes\" must be a non-negative integer"},
      {"raw_slope_zero.json", "field \"rescale_slope\" must not be 0"},
      {"raw_unknown_field.json", "field \"spacing\" is not a known sidecar field"},
      {"raw_data_file_missing.json", "does_not_exist.raw' does not exist"},
      {"raw_world_and_spacing.json", "cannot be combined with spacing_mm"},
      {"raw_world_singular.json", "voxel spacing along axis 1: 0 is outside the valid range"},
      {"raw_world_3_rows.json", "must be 4 rows of 4 numbers"},
      {"raw_not_json.json", "not valid JSON"},
      {"raw_top_level_array.json", "sidecar must be a JSON object"},
      {"dicom_mixed_series", "2 DICOM series in one folder"},
      {"dicom_missing_slice", "5 mm between positions 5 ('IM3.dcm') and 10 ('IM4.dcm') where the others are 2.5 mm (missing slice?)"},
      {"dicom_duplicate_position", "two slices at the same position 2.5 mm"},
      {"dicom_inconsistent_rows", "Rows x Columns differs between slices: 8 x 8 in 'IM1.dcm', 6 x 8 in 'IM3.dcm'"},
      {"dicom_inconsistent_spacing", "PixelSpacing differs between slices"},
      {"dicom_missing_position", "ImagePositionPatient (0020,0032) is missing"},
      {"dicom_claims_huge_rows", "fewer than the 8589672450 that Rows x Columns x BitsAllocated claim"},
      {"dicom_truncated_pixels", "IM3.dcm': file has 88 bytes of pixel data, fewer than the 128"},
      {"dicom_empty", "no DICOM image files (the folder holds no files)"},
      {"dicom_non_dicom_only", "no DICOM image files (3 files skipped"},
      {"dicom_single_file_truncated", "IM1.dcm': file has 68 bytes of pixel data, fewer than the 128"},
      {"not_dicom.dcm", "not a DICOM image"},
      // GDCM assert()s (Debian keeps them): the parse runs in a child process, whose abort is
      // reported with the file it was reading.
      {"dicom_gdcm_abort_meta_element", "IM1.dcm': corrupt DICOM: element (0002,0002) claims 775040561 bytes but the file has 664 left"},
      // meta_element and meta_compat are now refused before GDCM sees them (an element runs
      // past the end of the file); the explicit_prevalue pair still aborts GDCM in the child.
      {"dicom_gdcm_abort_meta_compat", "IM1.dcm': corrupt DICOM: element (0028,0100) claims 2 bytes but the file has 1 left"},
      {"dicom_gdcm_abort_explicit_prevalue_104", "malformed DICOM: parser aborted (signal 6"},
      {"dicom_gdcm_abort_explicit_prevalue_144", "malformed DICOM: parser aborted (signal 6"},
      // Found by fuzz_dicom: GDCM allocated and zeroed the 775 MB this 834-byte file claims.
      {"dicom_element_length_past_eof", "corrupt DICOM: element (0002,0002) claims 775040561 bytes"},
      // Found by fuzz_dicom: GDCM misreads a zeroed tail as a 1.28 GB element; the child's
      // address-space cap turns the allocation into a quick failure (GDCM: "not a DICOM file").
      {"dicom_gdcm_huge_allocation", "no DICOM image files (1 files skipped: IM1.dcm (not a DICOM file))"},
      {"dicom_gdcm_large_allocation", "no DICOM image files (1 files skipped: IM1.dcm (not a DICOM file))"},
      // Found by a mutation run: enough pixels for 8 x 8, but Pixel Data claims 3.7 GB.
      {"dicom_pixel_data_length_past_eof", "IM1.dcm': Pixel Data claims 3724542080 bytes but the file has 128"},
  };
  return m;
}

std::vector<std::string> corpusEntries() {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(badDir()))
    if (e.path().filename().string()[0] != '.') names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace

TEST_CASE("every bad-corpus entry is refused with a message naming it, quickly, without big allocations",
          "[io][corpus]") {
  const std::vector<std::string> names = corpusEntries();
  REQUIRE(names.size() >= 80);
  for (const std::string& name : names) {
    const std::string path = badDir() + "/" + name;
    INFO(path);
    test::resetLargestAllocation();
    const auto start = std::chrono::steady_clock::now();
    Result<Volume> result = makeError(ErrorCode::InvalidArgument, "not run");
    REQUIRE_NOTHROW(result = io::readVolume(path));
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    REQUIRE_FALSE(result.ok());
    const std::string& message = result.error().message;
    INFO(message);
    CHECK_FALSE(message.empty());
    CHECK_THAT(message, Catch::Contains(path));
    // Every entry is tiny: anything slow or large means a header's claim was believed.
    // (Two entries are fast only through the DICOM child's RLIMIT_AS cap, which sanitizer
    // builds cannot use: there GDCM really zeroes the hundreds of MB it was told about.)
    if (!(kSanitizerBuild && needsAddressSpaceCap(name))) CHECK(ms < 1000.0);
    CHECK(test::largestAllocation() < (size_t(16) << 20));
    auto expected = expectedMessages().find(name);
    CHECK(expected != expectedMessages().end());  // a new entry needs an expectation (and README line)
    if (expected != expectedMessages().end()) CHECK_THAT(message, Catch::Contains(expected->second));
  }
}

TEST_CASE("every expected bad-corpus entry exists", "[io][corpus]") {
  for (const auto& [name, fragment] : expectedMessages()) {
    INFO(name);
    CHECK(fs::exists(badDir() + "/" + name));
  }
}

TEST_CASE("a 1000^3 int16 header with a tiny file fails before allocating its 2 GB", "[io][corpus]") {
  // Plain file: refused by the file-size check before any voxel buffer exists.
  // Gzip file: the stream is read in 4 MiB chunks into a growing buffer, so the largest
  // allocation stays one chunk although the header claims 2e9 bytes.
  for (const char* name : {"nifti_dims_1000_cubed.nii", "nifti_dims_1000_cubed.nii.gz", "dicom_claims_huge_rows"}) {
    INFO(name);
    test::resetLargestAllocation();
    const auto start = std::chrono::steady_clock::now();
    auto v = io::readVolume(badDir() + "/" + name);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    REQUIRE_FALSE(v.ok());
    CHECK(test::largestAllocation() <= (size_t(4) << 20) + 4096);
    CHECK(ms < 200.0);
  }
}
