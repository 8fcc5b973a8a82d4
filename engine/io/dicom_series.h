// DICOM series reading with GDCM (which also decodes the compressed transfer syntaxes).
//
// A folder is scanned (not recursively; hidden files ignored); files GDCM cannot parse, or that
// hold no image, are skipped with a log note. The images are grouped by SeriesInstanceUID (files
// without one, as some anonymisers leave them, by "no-uid:<StudyInstanceUID>:<SeriesNumber>"):
// more than one series is an error listing each UID with its file count, unless `seriesUid`
// picks one.
// Rows, Columns, PixelSpacing, ImageOrientationPatient, BitsAllocated, PixelRepresentation and
// SamplesPerPixel must agree across slices. Slices are sorted by the projection of
// ImagePositionPatient onto the slice normal (row x column direction cosines); the slice step
// comes from the positions, never from SliceThickness, and must be uniform within
// max(0.01 mm, 1 %): a gap (missing slice) or duplicate positions are errors that name the
// positions and files. (A single-slice series uses SpacingBetweenSlices, else SliceThickness,
// else 1 mm.) Gantry tilt is kept exactly: the third voxel axis is the mean step between
// positions, so a tilted stack becomes a sheared but correct worldFromVoxel.
//
// Geometry: voxel i runs along a row (IOP's first triplet, spaced PixelSpacing[1], the
// column spacing), j down the rows (second triplet, PixelSpacing[0], the row spacing), k
// along the sorted slices; voxel (0,0,0) is the first slice's ImagePositionPatient. The LPS
// matrix built that way is turned into RAS by diag(-1, -1, 1, 1) on the left.
//
// Voxels: 8-bit unsigned -> uint8, 8-bit signed -> int16, 16-bit -> uint16/int16 as stored.
// Rescale slope/intercept come from the slices; if they differ between slices the volume is
// converted to float32 physical values (slope 1, intercept 0), since one pair cannot describe it.
// MONOCHROME1 is loaded as stored (not inverted); colour and multi-frame files are Unsupported.
//
// Isolation: Debian builds GDCM with assert() enabled, and some malformed files abort() inside
// it (no exception to catch). So every call parses in a forked child process (io/subprocess.h)
// that sends the volume or the error back over a pipe; the parent validates the sizes before it
// allocates and turns a child killed by a signal into InvalidFile "malformed DICOM: parser
// aborted (signal N, name) on '<file>'", naming the file the child was reading. A child silent
// for 60 s is killed ("parser stopped responding"). There is deliberately no in-process
// fallback: the engine targets Linux only, and an in-process path would bring the abort back
// exactly where it matters. Costs: one fork per call (the caller's page tables are copied, a few
// ms), and the volume is briefly in memory twice (child and parent).
#pragma once

#include <string>

#include "core/volume.h"

namespace af::io {

Result<Volume> readDicomSeries(const std::string& folder, const std::string& seriesUid = "");
// Reads the series that one .dcm file belongs to, from the files in its folder.
Result<Volume> readDicomSeriesOfFile(const std::string& file);

}  // namespace af::io
