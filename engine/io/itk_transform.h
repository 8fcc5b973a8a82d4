// ITK transform files (.tfm, the "#Insight Transform File V1.0" text format that ITK, 3D Slicer,
// elastix's transformix and ANTs read and write), so a registration can be carried to and from
// those tools (issue 15).
//
// Conventions. ITK works in LPS patient coordinates (+x left, +y posterior, +z superior); the
// engine in RAS. A transform file holds the transform that maps points of the fixed image's
// physical space to the moving image's (what ITK registration estimates and resampling uses):
// the engine's movingFromFixed, conjugated by F = diag(-1, -1, 1):
//   movingFromFixed_LPS = F * movingFromFixed_RAS * F.
// Written as AffineTransform_double_3_3 with centre (FixedParameters) 0: Parameters are the
// rotation row by row, then the translation; x' = A (x - c) + c + t in general.
//
// Read: one transform of type AffineTransform, MatrixOffsetTransformBase, Rigid3DTransform,
// Euler3DTransform, VersorRigid3DTransform or TranslationTransform (double or float, 3-D), and
// only when the result is rigid (a file with scaling, shear or a mirror is refused, as are
// composite files and other transform types).
#pragma once

#include <string>

#include "core/math.h"
#include "core/result.h"

namespace af::io {

std::string itkTransformText(const Mat4& movingFromFixedRas);
// Parses the text; `what` names the source in messages. Rigid check included.
Result<Mat4> parseItkTransform(const std::string& text, const std::string& what);

Result<Mat4> readItkTransformFile(const std::string& path);
Status writeItkTransformFile(const Mat4& movingFromFixedRas, const std::string& path);

// A .tfm file, or a file whose first line is the ITK header, as above; anything else as the
// engine's T.json (transform_json.h). Both must be rigid.
Result<Mat4> readRigidTransformAnyFormat(const std::string& path);

}  // namespace af::io
