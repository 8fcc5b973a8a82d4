#include "io/itk_transform.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <vector>

#include <glm/gtc/quaternion.hpp>

#include "io/file_util.h"
#include "io/output_file.h"
#include "io/transform_json.h"

namespace af::io {

namespace {

constexpr const char* kHeader = "#Insight Transform File V1.0";

// F * m * F with F = diag(-1, -1, 1): RAS <-> LPS (its own inverse).
Mat4 flipXY(const Mat4& m) {
  Mat4 f(1.0);
  f[0][0] = -1.0;
  f[1][1] = -1.0;
  return f * m * f;
}

bool startsWith(const std::string& s, const std::string& prefix) { return s.compare(0, prefix.size(), prefix) == 0; }

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t\r\n") - a + 1);
}

Result<std::vector<double>> numbers(const std::string& text, const std::string& what) {
  std::istringstream in(text);
  std::vector<double> out;
  std::string token;
  while (in >> token) {
    char* end = nullptr;
    const double v = std::strtod(token.c_str(), &end);
    if (end == token.c_str() || *end != '\0' || !std::isfinite(v))
      return makeError(ErrorCode::InvalidFile, what + ": '" + token + "' is not a finite number");
    out.push_back(v);
  }
  return out;
}

// Rotation about x, y, z by the given angles (radians), right-handed.
Mat3 rotX(double a) { return Mat3(glm::rotate(Mat4(1.0), a, Vec3(1, 0, 0))); }
Mat3 rotY(double a) { return Mat3(glm::rotate(Mat4(1.0), a, Vec3(0, 1, 0))); }
Mat3 rotZ(double a) { return Mat3(glm::rotate(Mat4(1.0), a, Vec3(0, 0, 1))); }

Mat4 fromMatrixOffset(const Mat3& a, const Vec3& translation, const Vec3& centre) {
  // x' = A (x - c) + c + t
  Mat4 m(a);
  const Vec3 offset = translation + centre - a * centre;
  m[3] = Vec4(offset, 1.0);
  return m;
}

}  // namespace

std::string itkTransformText(const Mat4& movingFromFixedRas) {
  const Mat4 m = flipXY(movingFromFixedRas);
  std::ostringstream out;
  out.precision(17);
  out << kHeader << "\n#Transform 0\nTransform: AffineTransform_double_3_3\nParameters:";
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out << ' ' << m[c][r];
  for (int r = 0; r < 3; ++r) out << ' ' << m[3][r];
  out << "\nFixedParameters: 0 0 0\n";
  return out.str();
}

Result<Mat4> parseItkTransform(const std::string& text, const std::string& what) {
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line) || trim(line) != kHeader)
    return makeError(ErrorCode::InvalidFile, what + " is not an ITK transform file (its first line is not '" +
                                                 std::string(kHeader) + "')");
  std::string type, params, fixedParams;
  int transforms = 0;
  while (std::getline(in, line)) {
    line = trim(line);
    if (startsWith(line, "Transform:")) {
      ++transforms;
      type = trim(line.substr(10));
    } else if (startsWith(line, "Parameters:")) {
      params = line.substr(11);
    } else if (startsWith(line, "FixedParameters:")) {
      fixedParams = line.substr(16);
    }
  }
  if (transforms == 0) return makeError(ErrorCode::InvalidFile, what + " holds no 'Transform:' line");
  if (transforms > 1 || startsWith(type, "CompositeTransform"))
    return makeError(ErrorCode::InvalidFile, what + " holds a composite of several transforms; only one rigid transform is accepted");
  AF_ASSIGN(const std::vector<double> p, numbers(params, what + ": Parameters"));
  AF_ASSIGN(const std::vector<double> fp, numbers(fixedParams, what + ": FixedParameters"));
  auto expect = [&](size_t n, size_t nf) -> Status {
    if (p.size() != n || fp.size() < nf)
      return makeError(ErrorCode::InvalidFile, what + ": a " + type + " needs " + std::to_string(n) + " Parameters and " +
                                                   std::to_string(nf) + " FixedParameters, the file has " +
                                                   std::to_string(p.size()) + " and " + std::to_string(fp.size()));
    return {};
  };
  const auto base = type.substr(0, type.find('_'));
  const bool threeD = type.size() > 4 && (type.find("_double_3_3") != std::string::npos ||
                                          type.find("_float_3_3") != std::string::npos ||
                                          type.find("_double_3") != std::string::npos || type.find("_float_3") != std::string::npos);
  if (!threeD) return makeError(ErrorCode::InvalidFile, what + ": transform type '" + type + "' is not a 3-D transform");
  Mat4 lps(1.0);
  if (base == "AffineTransform" || base == "MatrixOffsetTransformBase" || base == "Rigid3DTransform") {
    AF_TRY(expect(12, 3));
    Mat3 a;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) a[c][r] = p[size_t(r * 3 + c)];
    lps = fromMatrixOffset(a, Vec3(p[9], p[10], p[11]), Vec3(fp[0], fp[1], fp[2]));
  } else if (base == "Euler3DTransform") {
    AF_TRY(expect(6, 3));
    // ITK's default order is Z X Y (R = Rz Rx Ry); a fourth fixed parameter 1 selects Z Y X.
    const bool zyx = fp.size() >= 4 && fp[3] != 0.0;
    const Mat3 r = zyx ? rotZ(p[2]) * rotY(p[1]) * rotX(p[0]) : rotZ(p[2]) * rotX(p[0]) * rotY(p[1]);
    lps = fromMatrixOffset(r, Vec3(p[3], p[4], p[5]), Vec3(fp[0], fp[1], fp[2]));
  } else if (base == "VersorRigid3DTransform") {
    AF_TRY(expect(6, 3));
    const double s = p[0] * p[0] + p[1] * p[1] + p[2] * p[2];
    if (s > 1.0 + 1e-9) return makeError(ErrorCode::InvalidFile, what + ": the versor's length exceeds 1");
    const glm::dquat q(std::sqrt(std::max(0.0, 1.0 - s)), p[0], p[1], p[2]);
    lps = fromMatrixOffset(glm::mat3_cast(q), Vec3(p[3], p[4], p[5]), Vec3(fp[0], fp[1], fp[2]));
  } else if (base == "TranslationTransform") {
    AF_TRY(expect(3, 0));
    lps = glm::translate(Mat4(1.0), Vec3(p[0], p[1], p[2]));
  } else {
    return makeError(ErrorCode::InvalidFile, what + ": transform type '" + type +
                                                 "' is not a rigid transform (accepted: AffineTransform, "
                                                 "MatrixOffsetTransformBase, Rigid3DTransform, Euler3DTransform, "
                                                 "VersorRigid3DTransform, TranslationTransform)");
  }
  const Mat4 ras = flipXY(lps);
  if (!allFinite(ras)) return makeError(ErrorCode::InvalidFile, what + ": the transform is not finite");
  AF_TRY(checkRigid(ras, what));
  return ras;
}

Result<Mat4> readItkTransformFile(const std::string& path) {
  AF_TRY(checkInputFile(path, "ITK transform file"));
  std::ifstream in(path);
  if (!in) return makeError(ErrorCode::IoError, "cannot open ITK transform file '" + path + "'");
  std::ostringstream text;
  text << in.rdbuf();
  return parseItkTransform(text.str(), "ITK transform file '" + path + "'");
}

Status writeItkTransformFile(const Mat4& movingFromFixedRas, const std::string& path) {
  AF_TRY(checkRigid(movingFromFixedRas, "the transform written to '" + path + "'"));
  return writeFileAtomically(path, itkTransformText(movingFromFixedRas));
}

Result<Mat4> readRigidTransformAnyFormat(const std::string& path) {
  const bool tfm = path.size() >= 4 && path.compare(path.size() - 4, 4, ".tfm") == 0;
  bool header = false;
  if (!tfm) {
    std::ifstream in(path);
    std::string first;
    header = in && std::getline(in, first) && trim(first) == kHeader;
  }
  if (tfm || header) return readItkTransformFile(path);
  return readTransformFile(path, true);
}

}  // namespace af::io
