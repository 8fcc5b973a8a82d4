// The documented input ranges end to end (issue 17): this test reads the table "Checked ranges"
// of docs/INPUT_RANGES.md and, for every row, runs the row's option and writes the row's JSON key
// with values just outside each bound (and NaN and infinity), expecting a refusal that names the
// option or key, the value and the documented range, with nothing written; values at the bounds
// must pass the range check. Every row needs a probe below and every probe a row, so the table,
// the programs and this test cannot drift apart. No run needs real inputs: options are checked
// at parse time and JSON keys where the file is read, both before any input is opened.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "golden/cli_runner.h"
#include "support/test_paths.h"

using namespace af;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct DocRow {
  std::string quantity, option, jsonKey, unit, range;
  double min = 0.0, max = 0.0;
  bool whole = false;  // an integer quantity ("whole" opens its Why cell)
  std::string rangeText() const { return unit.empty() ? range : range + " " + unit; }
};

std::string trimCell(std::string s) {
  const auto keep = [](char c) { return c != ' ' && c != '`'; };
  while (!s.empty() && !keep(s.front())) s.erase(s.begin());
  while (!s.empty() && !keep(s.back())) s.pop_back();
  return s == "—" ? "" : s;
}

std::vector<std::string> cellsOf(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line.substr(1));  // after the leading '|'
  for (std::string cell; std::getline(in, cell, '|');) cells.push_back(trimCell(cell));
  return cells;
}

std::vector<DocRow> readDocTable() {
  const std::string path = test::testDataDir() + "/../../docs/INPUT_RANGES.md";
  std::ifstream in(path);
  REQUIRE(in.good());
  std::string line;
  while (std::getline(in, line) && line != "## Checked ranges") {
  }
  while (std::getline(in, line) && line.rfind("| Quantity", 0) != 0) {
  }
  std::getline(in, line);  // |---|---|...
  std::vector<DocRow> rows;
  while (std::getline(in, line) && line.rfind("|", 0) == 0) {
    const std::vector<std::string> c = cellsOf(line);
    INFO(line);
    REQUIRE(c.size() == 6);
    DocRow r{c[0], c[1], c[2], c[3], c[4]};
    REQUIRE(std::sscanf(r.range.c_str(), "[%lf, %lf]", &r.min, &r.max) == 2);
    REQUIRE(r.min < r.max);
    r.whole = c[5].rfind("whole", 0) == 0;
    rows.push_back(r);
  }
  return rows;
}

std::string replaceAll(std::string text, const std::string& from, const std::string& to) {
  for (size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

// How one option or key is run: `command` plus `part` with {v} the value's text, {tmp} the run's
// folder (which must stay empty but for the inputs the test writes). JSON probes instead write
// `file` as {tmp}/in.json with the value at `key` (where `slot` holds "@V@"). The bounds of all
// probes of one command are tried together, in one run with every value at its lower bound and
// one with every value at its upper bound: the run either succeeds (acceptsBounds) or fails later
// on an input that does not exist, and must not name a range.
struct Probe {
  std::string program = test::cliPath();
  std::string command, part;
  bool acceptsBounds = false;
  bool atMin = true, atMax = true;  // bounds that other fields' constraints allow (SOD < SID <= 5000)
  json file;                        // JSON probes: the file around the value
  std::string key;                  // its dotted path
  json slot = "@V@";                // what goes there, "@V@" standing for the value
};

// carm reads a pose file and each option overrides one field, so an option's run changes only it.
const std::string kCarmBase = "carm --carm {tmp}/base.json --save-pose {tmp}/saved.json";

json basePose() {
  return {{"primary_deg", 0}, {"secondary_deg", 0}, {"sid_mm", 1200}, {"sod_mm", 800},
          {"detector_px", {64, 64}}, {"pixel_mm", 0.5}};
}

// The node at a dotted path; a number indexes an array ("samples.0.rotation_deg").
json& at(json& j, const std::string& dotted) {
  json* node = &j;
  std::stringstream in(dotted);
  for (std::string key; std::getline(in, key, '.');) node = node->is_array() ? &(*node)[std::stoul(key)] : &(*node)[key];
  return *node;
}

json baseScene() {
  return {{"carm", basePose()},
          {"mesh", {{"file", "mesh.ply"}}},
          {"soft_tissue", {{"file", "ct.nii.gz"}}},
          {"fluoro", {{"file", "frames"}}},
          {"volume_view", {{"file", "volume.nii.gz"}, {"camera", {{"orbit", json::object()}}}}}};
}

// A calibration file of four samples on a 10 deg grid, every deviation zero.
json baseCalibration() {
  json samples = json::array();
  for (double secondary : {0.0, 10.0})
    for (double primary : {0.0, 10.0})
      samples.push_back({{"primary_deg", primary}, {"secondary_deg", secondary}, {"rotation_deg", {0, 0, 0}},
                         {"source_offset_mm", {0, 0, 0}}, {"detector_offset_mm", {0, 0, 0}}});
  return {{"format", "angiofuse-carm-calibration"}, {"version", 1}, {"samples", samples}};
}

// A raw volume's sidecar; its voxel file does not exist, so a valid sidecar fails there.
json baseRawSidecar() {
  return {{"file", "none.raw"}, {"dims", {4, 4, 4}}, {"voxel_type", "uint8"}, {"spacing_mm", {1, 1, 1}}};
}

// Probes of `command` + " " + option + " {v}", one per option, under "<name> <option>".
void addOptions(std::map<std::string, Probe>& p, const std::string& name, const std::string& command,
                std::initializer_list<const char*> options) {
  for (const char* o : options) p[name + " " + o] = {test::cliPath(), command, std::string(o) + " {v}"};
}

std::map<std::string, Probe> optionProbes() {
  const std::string drr = "drr --in {tmp}/none.nii.gz --carm {tmp}/none.json --out {tmp}/drr.png";
  const std::string fluoro = "fluoro --carm {tmp}/none.json --out {tmp}/frames";
  const std::string motion = "motion-check --volume {tmp}/none.nii.gz --carm {tmp}/none.json --frame {tmp}/none.png";
  const std::string vr = "vr --in {tmp}/none.nii.gz --out {tmp}/vr.png";
  const std::string mpr = "mpr --in {tmp}/none.nii.gz --out {tmp}/mpr.png";
  const std::string analyze = "analyze --in {tmp}/none.nii.gz --out {tmp}/report.json";
  // The transform file is read before the phantom is generated, so valid values stop there.
  const std::string phantom = "phantom --kind angio --out {tmp}/p.nii.gz --moving-from-fixed {tmp}/none.json";
  const std::string endoscope = "endoscope --in {tmp}/none.nii.gz --out {tmp}/e.png --dir 0 1 0";
  std::map<std::string, Probe> p;
  const std::pair<const char*, const char*> carm[] = {
      {"--primary", "{v}"}, {"--secondary", "{v}"}, {"--detector-rotation", "{v}"}, {"--sid", "{v}"},
      {"--sod", "{v}"}, {"--detector-px", "{v} 64"}, {"--pixel-mm", "{v}"}, {"--principal-offset-mm", "{v} 0"},
      {"--table-offset-mm", "0 0 {v}"}, {"--isocenter-mm", "{v} 0 0"}};
  for (const auto& [option, values] : carm)
    p[std::string("carm ") + option] = {test::cliPath(), kCarmBase, std::string(option) + " " + values, true};
  p["carm --sod"].atMax = false;
  addOptions(p, "drr", drr, {"--step-mm", "--mu-water"});
  addOptions(p, "fluoro", fluoro, {"--step-mm", "--frames", "--dose", "--wire-speed", "--wire-start", "--sweep-primary-deg"});
  addOptions(p, "motion-check", motion, {"--check-size", "--threshold-mm", "--step-mm"});
  addOptions(p, "vr", vr,
             {"--width", "--height", "--fov-deg", "--azimuth-deg", "--elevation-deg", "--roll-deg", "--distance-mm",
              "--step-mm", "--early-termination", "--depth-shading", "--iso-refine-mm", "--frames"});
  addOptions(p, "register", "register --fixed {tmp}/none.nii.gz --moving {tmp}/none.nii.gz --out {tmp}/t.json",
             {"--bins", "--levels", "--samples", "--search-deg", "--search-mm"});
  addOptions(p, "segment", "segment --in {tmp}/none.nii.gz --out {tmp}/v.ply",
             {"--min-component", "--smooth", "--max-triangles", "--threads"});
  addOptions(p, "analyze", analyze, {"--threads"});
  addOptions(p, "phantom", phantom, {"--size"});
  addOptions(p, "mpr", mpr, {"--pixel-mm", "--thickness-mm", "--step-mm"});
  addOptions(p, "endoscope", endoscope + " --eye 0 0 0",
             {"--fov-deg", "--near-mm", "--step-mm", "--adaptive-near-mm", "--adaptive-max-step", "--depth-shading",
              "--eye-separation-mm", "--convergence-mm", "--frames", "--target-fps", "--hq-step-mm-factor"});
  addOptions(p, "fly", "fly --in {tmp}/none.nii.gz --centrelines {tmp}/none.json --out {tmp}/fly",
             {"--speed-mm-per-s", "--fps", "--max-frames", "--look-ahead-mm"});
  // --opacity-threshold is required: the other pick options' runs give it (a command of their own).
  const std::string pick = "pick --in {tmp}/none.nii.gz --eye 0 0 0 --dir 0 1 0";
  addOptions(p, "pick", pick, {"--opacity-threshold"});
  addOptions(p, "pick", pick + " --opacity-threshold 0.5", {"--sample-threshold", "--step-mm", "--max-distance-mm"});
  // World positions, one component probed.
  p["carm --point"] = {test::cliPath(), kCarmBase, "--point {v} 0 0", true};
  p["vr --center"] = {test::cliPath(), vr, "--center 0 {v} 0"};
  p["mpr --cursor"] = {test::cliPath(), mpr, "--cursor 0 0 {v}"};
  p["analyze --aneurysm-seed"] = {test::cliPath(), analyze, "--aneurysm-seed {v} 0 0"};
  p["phantom --origin-offset"] = {test::cliPath(), phantom, "--origin-offset 0 {v} 0"};
  p["endoscope --eye"] = {test::cliPath(), endoscope, "--eye {v} 0 0"};  // a command of its own: the others give --eye
  // The output folder cannot be made where a file lies, so a valid count stops before the demo runs.
  addOptions(p, "demo", "demo --out {tmp}/base.json", {"--frames"});
  // The live programs would start on valid values: only the refusals are run.
  for (const char* o : {"--moving-samples-per-voxel", "--width", "--frames", "--soak-minutes"})
    p[std::string("angiofuse-trace ") + o] = {test::tracePath(), "--out {tmp}/trace", std::string(o) + " {v}", false, false, false};
  for (const char* o : {"--height", "--frames", "--motion-check-period"})
    p[std::string("angiofuse-viewer ") + o] = {test::viewerPath(), "", std::string(o) + " {v}", false, false, false};
  return p;
}

// A probe writing `file` with the value at the dotted `key` (its slot: the value, or a vector
// holding it).
Probe jsonProbe(const std::string& command, const json& file, const std::string& key, const json& slot = "@V@",
                bool acceptsBounds = false) {
  Probe probe{test::cliPath(), command, "", acceptsBounds};
  probe.file = file;
  probe.key = key;
  probe.slot = slot;
  return probe;
}

std::map<std::string, Probe> jsonProbes() {
  std::map<std::string, Probe> p;
  const std::map<std::string, json> pose = {
      {"primary_deg", "@V@"}, {"secondary_deg", "@V@"}, {"detector_rotation_deg", "@V@"}, {"sid_mm", "@V@"},
      {"sod_mm", "@V@"}, {"detector_px", {"@V@", 64}}, {"pixel_mm", {0.5, "@V@"}},
      {"principal_point_offset_mm", {0, "@V@"}}, {"table_offset_mm", {"@V@", 0, 0}},
      {"isocenter_mm", {0, "@V@", 0}}, {"clip_near_mm", "@V@"}, {"clip_far_mm", "@V@"}};
  for (const auto& [key, slot] : pose) {
    Probe probe = jsonProbe("carm --carm {tmp}/in.json --save-pose {tmp}/saved.json", basePose(), key, slot, true);
    probe.atMax = key != "sod_mm" && key != "clip_near_mm";  // SOD < SID <= 5000; near < far <= 1e5
    probe.atMin = key != "clip_far_mm" && key != "sid_mm";   // far > near = 50 by default; SID > SOD = 800
    p["pose: " + key] = probe;
  }
  const std::map<std::string, json> scene = {
      {"fluoro.fps", "@V@"}, {"volume_view.width", "@V@"}, {"volume_view.height", "@V@"},
      {"volume_view.camera.orbit.fov_deg", "@V@"}, {"volume_view.camera.orbit.azimuth_deg", "@V@"},
      {"volume_view.camera.orbit.elevation_deg", "@V@"}, {"volume_view.camera.orbit.roll_deg", "@V@"},
      {"volume_view.camera.orbit.distance_mm", "@V@"}, {"volume_view.camera.orbit.center_mm", {"@V@", 0, 0}},
      {"volume_view.render.step_mm", "@V@"}, {"volume_view.render.early_termination", "@V@"},
      {"volume_view.render.depth_shading", "@V@"}, {"volume_view.render.iso_refine_mm", "@V@"},
      {"volume_view.render.adaptive.full_resolution_mm", "@V@"},
      {"soft_tissue.slab.thickness_mm", "@V@"}, {"soft_tissue.slab.center_mm", {0, "@V@", 0}},
      {"soft_tissue.samples_per_voxel", "@V@"}, {"blend.vessel.layer_weight", "@V@"},
      {"blend.vessel.fluoro_weight", "@V@"}, {"blend.sharpen", "@V@"}, {"blend.tint", {1, "@V@", 1}},
      {"mesh.rgb", {0.5, 0.5, "@V@"}}, {"mesh.ambient", "@V@"}};
  for (const auto& [key, slot] : scene)
    p["scene: " + key] = jsonProbe("render --scene {tmp}/in.json --out {tmp}/render.png", baseScene(), key, slot);
  // A scene whose volume view looks through the endoscopic camera (a command of its own, so that
  // its bounds go into a file of its own).
  json endoscopeScene = baseScene();
  at(endoscopeScene, "volume_view.camera") = {{"endoscope", {{"eye_mm", {0, 0, 0}}, {"dir", {0, 1, 0}}}}};
  const std::map<std::string, json> endoscope = {{"volume_view.camera.endoscope.fov_deg", "@V@"},
                                                  {"volume_view.camera.endoscope.near_mm", "@V@"},
                                                  {"volume_view.camera.endoscope.eye_mm", {0, 0, "@V@"}}};
  for (const auto& [key, slot] : endoscope)
    p["scene: " + key] =
        jsonProbe("render --scene {tmp}/in.json --out {tmp}/render.png --view volume", endoscopeScene, key, slot);
  // Calibration files: the value goes into the first sample. A deviation at its bound is a valid
  // table (carm runs); an angle at its bound leaves the grid uneven, refused later (and without
  // --save-pose: a command of its own).
  const std::map<std::string, json> calibration = {
      {"primary_deg", "@V@"}, {"secondary_deg", "@V@"}, {"rotation_deg", {"@V@", 0, 0}},
      {"source_offset_mm", {0, "@V@", 0}}, {"detector_offset_mm", {0, 0, "@V@"}}};
  for (const auto& [key, slot] : calibration) {
    const bool angle = key == "primary_deg" || key == "secondary_deg";
    const std::string command = std::string("carm --carm {tmp}/base.json --calibration {tmp}/in.json") +
                                (angle ? "" : " --save-pose {tmp}/saved.json");
    p["calibration: samples[]." + key] = jsonProbe(command, baseCalibration(), "samples.0." + key, slot, !angle);
  }
  // Raw volume sidecars, read by info.
  for (const auto& [key, slot] : std::map<std::string, json>{{"dims", {"@V@", 4, 4}}, {"spacing_mm", {1, "@V@", 1}}})
    p["raw: " + key] = jsonProbe("info --in {tmp}/in.json", baseRawSidecar(), key, slot);
  return p;
}

// Text that reads back as exactly this value and that a message repeats unchanged.
std::string valueText(double v, bool whole) {
  char text[40];
  if (whole) std::snprintf(text, sizeof text, "%.0f", v);
  else std::snprintf(text, sizeof text, "%.10g", v);
  return text;
}

struct Outcome {
  test::CliResult result;
  std::set<std::string> leftBehind;  // what the run wrote into its folder
};

// One run: `values` pairs probes of one command with the value text each gets.
Outcome run(const std::vector<std::pair<const Probe*, std::string>>& values) {
  static int counter = 0;
  const std::string dir = test::makeTempDir("input-range-" + std::to_string(counter++));
  const Probe& first = *values.front().first;
  std::string args = first.command;
  std::set<std::string> inputs = {"in.json", "base.json"};
  std::ofstream(dir + "/base.json") << basePose().dump();
  if (!first.file.is_null()) {
    json file = first.file;
    std::map<std::string, std::string> texts;
    for (size_t k = 0; k < values.size(); ++k) {
      const std::string sentinel = "@V" + std::to_string(k) + "@";
      at(file, values[k].first->key) = json::parse(replaceAll(values[k].first->slot.dump(), "@V@", sentinel));
      texts["\"" + sentinel + "\""] = values[k].second;
    }
    std::string text = file.dump();
    for (const auto& [sentinel, value] : texts) text = replaceAll(text, sentinel, value);
    std::ofstream(dir + "/in.json") << text;
  }
  for (const auto& [probe, value] : values) {  // piecewise: " " + std::string trips GCC 12's false -Wrestrict
    args += ' ';
    args += replaceAll(probe->part, "{v}", value);
  }
  // exec without a shell (no paths here hold spaces): a third of the time of sh + timeout + program.
  std::vector<std::string> argv;
  std::stringstream words(replaceAll(args, "{tmp}", dir));
  for (std::string word; words >> word;) argv.push_back(word);
  Outcome o;
  const test::ArgvResult r = test::runArgv(first.program, argv, 60.0);
  o.result = r;
  for (const auto& e : fs::directory_iterator(dir))
    if (!inputs.count(e.path().filename().string())) o.leftBehind.insert(e.path().filename().string());
  return o;
}

// The last component of a key path or the option: what the message must name.
std::string fieldOf(const std::string& cell) { return cell.substr(cell.find_last_of(" .") + 1); }

// The message must read "<field>: <value> is outside the valid range <range>", the field with
// an optional component index ("detector_px[0]").
void expectRefused(const Probe& probe, const std::string& cell, const std::string& value, const std::string& range) {
  const Outcome o = run({{&probe, value}});
  const test::CliResult& r = o.result;
  INFO(cell << " = " << value << "\nexit " << r.exitCode << "\nstderr: " << r.err);
  CHECK(r.exitCode != 0);
  CHECK(r.exitCode < 124);  // not a timeout or a signal
  const size_t found = r.err.find(": " + value + " is outside the valid range " + range);
  REQUIRE(found != std::string::npos);
  std::string named = r.err.substr(0, found);
  if (!named.empty() && named.back() == ']') named.erase(named.find_last_of('['));
  const std::string field = fieldOf(cell);
  CHECK((named.size() >= field.size() && named.compare(named.size() - field.size(), field.size(), field) == 0));
  CHECK(r.err.find("internal error") == std::string::npos);
  CHECK(o.leftBehind.empty());
}

void expectBoundsPass(const std::vector<std::pair<const Probe*, std::string>>& values, const std::string& what) {
  const Outcome o = run(values);
  const test::CliResult& r = o.result;
  INFO(what << "\nexit " << r.exitCode << "\nstderr: " << r.err);
  CHECK(r.err.find("outside the valid range") == std::string::npos);
  CHECK(r.err.find("internal error") == std::string::npos);
  if (values.front().first->acceptsBounds) CHECK(r.exitCode == 0);
}

}  // namespace

TEST_CASE("input ranges: every row of docs/INPUT_RANGES.md has a probe and every probe a row", "[golden][cli][input-ranges]") {
  const std::vector<DocRow> rows = readDocTable();
  REQUIRE(rows.size() >= 30);
  std::set<std::string> options, keys;
  for (const DocRow& r : rows) {
    INFO(r.quantity);
    CHECK((!r.option.empty() || !r.jsonKey.empty()));
    if (!r.option.empty()) CHECK(options.insert(r.option).second);
    if (!r.jsonKey.empty()) CHECK(keys.insert(r.jsonKey).second);
  }
  for (const auto& [cell, probe] : optionProbes()) {
    INFO("option probe without a row: " << cell);
    CHECK(options.erase(cell) == 1);
  }
  for (const auto& [cell, probe] : jsonProbes()) {
    INFO("JSON probe without a row: " << cell);
    CHECK(keys.erase(cell) == 1);
  }
  for (const std::string& cell : options) FAIL_CHECK("row without an option probe: " << cell);
  for (const std::string& cell : keys) FAIL_CHECK("row without a JSON probe: " << cell);
}

TEST_CASE("input ranges: values outside each documented range are refused, naming field, value and range", "[golden][cli][input-ranges]") {
  const auto options = optionProbes();
  const auto keys = jsonProbes();
  // The bounds, gathered per command (and file) for one run at the lower and one at the upper.
  std::map<std::string, std::vector<std::pair<const Probe*, std::string>>> lows, highs;
  const char* nonFinite[] = {"nan", "inf", "-1e999"};
  int row = 0;
  for (const DocRow& r : readDocTable()) {
    // Just outside: one for a count, else a millionth of the bound (at least 1e-6).
    const auto step = [&](double bound) { return r.whole ? 1.0 : 1e-6 * std::max(1.0, std::abs(bound)); };
    const std::string below = valueText(r.min - step(r.min), r.whole), above = valueText(r.max + step(r.max), r.whole);
    for (const auto* probes : {&options, &keys}) {
      const std::string& cell = probes == &options ? r.option : r.jsonKey;
      if (!probes->count(cell)) continue;
      const Probe& probe = probes->at(cell);
      expectRefused(probe, cell, below, r.rangeText());
      expectRefused(probe, cell, above, r.rangeText());
      // NaN and infinities on the command line, one a row (JSON has none: see the next test).
      if (probes == &options) expectRefused(probe, cell, nonFinite[row++ % 3], r.rangeText());
      const std::string group = probe.program + probe.command;
      if (probe.atMin) lows[group].push_back({&probe, valueText(r.min, r.whole)});
      if (probe.atMax) highs[group].push_back({&probe, valueText(r.max, r.whole)});
    }
  }
  for (const auto* bounds : {&lows, &highs})
    for (const auto& [group, values] : *bounds) expectBoundsPass(values, (bounds == &lows ? "lower bounds: " : "upper bounds: ") + group);
}

TEST_CASE("input ranges: a JSON number beyond double (1e999) is refused by the parser, naming the file", "[golden][cli][input-ranges]") {
  // JSON has no NaN or infinity; the nearest a file gets is a number that overflows.
  const auto probes = jsonProbes();
  for (const std::string& cell : {std::string("pose: sid_mm"), std::string("scene: volume_view.camera.orbit.fov_deg")}) {
    const Probe& probe = probes.at(cell);
    const Outcome o = run({{&probe, "1e999"}});
    INFO(cell << "\nstderr: " << o.result.err);
    CHECK(o.result.exitCode == 1);
    CHECK(o.result.err.find("in.json") != std::string::npos);
    CHECK(o.result.err.find("1e999") != std::string::npos);
    CHECK(o.result.err.find("internal error") == std::string::npos);
    CHECK(o.leftBehind.empty());
  }
}

TEST_CASE("input ranges: the issue's examples are refused before anything is allocated", "[golden][cli][input-ranges]") {
  const std::string dir = test::makeTempDir("input-range-issue");
  struct Example {
    std::string args, expected;
  };
  std::ofstream(dir + "/pose.json") << R"({"primary_deg": 0, "secondary_deg": 0, "sid_mm": 1200, "sod_mm": 800,
                                          "detector_px": [64, 64], "pixel_mm": 1e-300})";
  const std::string carm = "carm --primary 0 --secondary 0 --sid 1200 --sod 800 --save-pose " + dir + "/saved.json";
  const Example examples[] = {
      {carm + " --detector-px 64 64 --pixel-mm 1e-320", "--pixel-mm: 1e-320 is outside the valid range [0.01, 10] mm"},
      {carm + " --detector-px 100000 100000 --pixel-mm 0.5", "--detector-px: 100000 is outside the valid range [1, 8192] px"},
      {"fluoro --carm " + dir + "/pose.json --out " + dir + "/frames --frames 1e9",
       "--frames: 1e9 is outside the valid range [1, 1000000] frames"},
      {"fluoro --carm " + dir + "/pose.json --out " + dir + "/frames",
       "pixel_mm[0]: 1e-300 is outside the valid range [0.01, 10] mm"},
  };
  for (const Example& e : examples) {
    const test::CliResult r = test::runProgram("timeout 60 " + test::cliPath(), e.args);
    INFO(e.args << "\nexit " << r.exitCode << "\nstderr: " << r.err);
    CHECK(r.exitCode != 0);
    CHECK(r.err.find(e.expected) != std::string::npos);
    CHECK(r.err.find("degenerate") == std::string::npos);
    CHECK_FALSE(fs::exists(dir + "/frames"));
    CHECK_FALSE(fs::exists(dir + "/saved.json"));
  }
}
