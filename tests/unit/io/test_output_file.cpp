// The output rule of io/output_file.h, for the rule itself and for every writer that follows it:
// run as root, `register --out /dev/null` used to replace the device node with a regular file,
// since the temporary-file-plus-rename writers renamed over whatever the path was (issue 18).
// /dev/null itself is only ever given to the check, never to a writer.
#include <catch2/catch.hpp>

#include <sys/stat.h>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "io/file_util.h"
#include "io/frame_files.h"
#include "io/image_io.h"
#include "io/mesh_io.h"
#include "io/output_file.h"
#include "io/transform_json.h"
#include "io/volume_reader.h"
#include "support/special_files.h"
#include "support/test_paths.h"

using namespace af;
namespace fs = std::filesystem;

namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

size_t entriesIn(const std::string& dir) {
  size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

Mesh triangle() {
  Mesh m;
  m.positionsMm = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.indices = {0, 1, 2};
  return m;
}

Volume tinyVolume() { return Volume::create({2, 2, 2}, VoxelType::UInt8, Mat4(1.0)).value(); }

// Every writer of the engine, by the extension it needs.
struct Writer {
  const char* name;
  const char* extension;
  std::function<Status(const std::string&)> write;
};
const Writer kWriters[] = {
    {"writePng", ".png", [](const std::string& p) { return io::writePng(Image(2, 2), p, {0.0, 1.0}); }},
    {"writeMesh ply", ".ply", [](const std::string& p) { return io::writeMesh(triangle(), p); }},
    {"writeMesh stl", ".stl", [](const std::string& p) { return io::writeMesh(triangle(), p); }},
    {"writeTransformFile", ".json", [](const std::string& p) { return io::writeTransformFile(Mat4(1.0), p); }},
    {"writeVolume nii.gz", ".nii.gz", [](const std::string& p) { return io::writeVolume(tinyVolume(), p); }},
    {"writeFileAtomically", ".txt", [](const std::string& p) { return io::writeFileAtomically(p, "text\n"); }},
    {"createFrameWriter avi", ".avi",
     [](const std::string& p) -> Status {
       AF_ASSIGN(auto writer, io::createFrameWriter(p, 16, 16, 15.0));
       AF_TRY(writer->write(Image(16, 16)));
       return writer->close();
     }},
};

}  // namespace

TEST_CASE("an output path that is no regular file is refused and left as it was", "[io][output]") {
  const std::string dir = test::makeTempDir("output-kinds");
  const std::string fifo = dir + "/fifo.out", folder = dir + "/folder.out", socket = dir + "/socket.out";
  REQUIRE(::mkfifo(fifo.c_str(), 0644) == 0);
  fs::create_directories(folder);
  REQUIRE(test::makeSocketFile(socket));
  const std::pair<std::string, const char*> cases[] = {
      {fifo, "is a FIFO"}, {folder, "is a directory"}, {socket, "is a socket"}, {"/dev/null", "is a character device"}};
  for (const auto& [path, kind] : cases) {
    const auto target = io::outputTarget(path);
    INFO(path << ": " << (target.ok() ? "accepted" : target.error().message));
    REQUIRE_FALSE(target.ok());
    CHECK(target.error().code == ErrorCode::InvalidArgument);
    CHECK_THAT(target.error().message, Catch::Contains(path) && Catch::Contains(kind) && Catch::Contains("not a regular file"));
  }
  CHECK(fs::is_fifo(fifo));
  CHECK(fs::is_socket(socket));
  CHECK(fs::is_character_file("/dev/null"));
  // Absent (in an existing folder) and regular files are fine; a missing folder is named.
  CHECK(io::outputTarget(dir + "/new.out").ok());
  std::ofstream(dir + "/old.out") << "x";
  CHECK(io::outputTarget(dir + "/old.out").ok());
  const auto noFolder = io::outputTarget(dir + "/missing/x.out");
  REQUIRE_FALSE(noFolder.ok());
  CHECK_THAT(noFolder.error().message, Catch::Contains("does not exist"));
}

TEST_CASE("a symbolic link is written through: the link stays, its target is replaced or created", "[io][output]") {
  const std::string dir = test::makeTempDir("output-links");
  fs::create_directories(dir + "/results");
  std::ofstream(dir + "/results/real.txt") << "old";
  fs::create_symlink("results/real.txt", dir + "/link.txt");           // relative to the link's folder
  fs::create_symlink(dir + "/link.txt", dir + "/link2.txt");            // a chain
  fs::create_symlink("results/new.txt", dir + "/dangling.txt");        // its target does not exist yet
  fs::create_symlink("loop_b.txt", dir + "/loop_a.txt");
  fs::create_symlink("loop_a.txt", dir + "/loop_b.txt");

  REQUIRE(io::writeFileAtomically(dir + "/link.txt", "one").ok());
  CHECK(fs::is_symlink(dir + "/link.txt"));
  CHECK(slurp(dir + "/results/real.txt") == "one");
  REQUIRE(io::writeFileAtomically(dir + "/link2.txt", "two").ok());
  CHECK(fs::is_symlink(dir + "/link2.txt"));
  CHECK(slurp(dir + "/results/real.txt") == "two");
  REQUIRE(io::writeFileAtomically(dir + "/dangling.txt", "three").ok());
  CHECK(fs::is_symlink(dir + "/dangling.txt"));
  CHECK(slurp(dir + "/results/new.txt") == "three");

  const auto loop = io::outputTarget(dir + "/loop_a.txt");
  REQUIRE_FALSE(loop.ok());
  CHECK_THAT(loop.error().message, Catch::Contains("symbolic links to follow"));
  // A link to something that is no regular file is refused, and says which target.
  REQUIRE(::mkfifo((dir + "/results/fifo").c_str(), 0644) == 0);
  fs::create_symlink("results/fifo", dir + "/to_fifo.txt");
  const auto toFifo = io::writeFileAtomically(dir + "/to_fifo.txt", "x");
  REQUIRE_FALSE(toFifo.ok());
  CHECK_THAT(toFifo.error().message, Catch::Contains("its link target") && Catch::Contains("is a FIFO"));
  CHECK(fs::is_symlink(dir + "/to_fifo.txt"));
  CHECK(fs::is_fifo(dir + "/results/fifo"));
  CHECK(entriesIn(dir + "/results") == 3);  // real.txt, new.txt, fifo: no temporary left
}

TEST_CASE("every writer refuses a FIFO or a folder at its path, writes through links and leaves no temporary", "[io][output]") {
  for (const Writer& w : kWriters) {
    INFO(w.name);
    const std::string dir = test::makeTempDir("output-writer");
    const std::string fifo = dir + "/fifo" + w.extension, folder = dir + "/folder" + w.extension;
    REQUIRE(::mkfifo(fifo.c_str(), 0644) == 0);
    fs::create_directories(folder);
    for (const std::string& path : {fifo, folder}) {
      const Status s = w.write(path);
      INFO(path << ": " << (s.ok() ? "written" : s.error().message));
      REQUIRE_FALSE(s.ok());
      CHECK_THAT(s.error().message, Catch::Contains(path) && Catch::Contains("not a regular file"));
    }
    CHECK(fs::is_fifo(fifo));
    CHECK(fs::is_directory(folder));
    fs::create_directories(dir + "/out");
    fs::create_symlink(std::string("out/target") + w.extension, dir + "/link" + w.extension);
    const Status through = w.write(dir + "/link" + w.extension);
    INFO((through.ok() ? "" : through.error().message));
    REQUIRE(through.ok());
    CHECK(fs::is_symlink(dir + "/link" + w.extension));
    CHECK(fs::file_size(dir + "/out/target" + std::string(w.extension)) > 0);
    CHECK(entriesIn(dir) == 4);  // fifo, folder, out, link
    CHECK(entriesIn(dir + "/out") == 1);
  }
}

TEST_CASE("the input check names what is there instead of a regular file", "[io][output]") {
  const std::string dir = test::makeTempDir("input-kinds");
  REQUIRE(::mkfifo((dir + "/f.png").c_str(), 0644) == 0);
  fs::create_directories(dir + "/d.png");
  fs::create_symlink("nothing.png", dir + "/dangling.png");
  CHECK_THAT(io::checkInputFile(dir + "/f.png", "image").error().message, Catch::Contains("is a FIFO, not a regular file"));
  CHECK_THAT(io::checkInputFile(dir + "/d.png", "image").error().message, Catch::Contains("is a directory"));
  CHECK_THAT(io::checkInputFile(dir + "/dangling.png", "image").error().message, Catch::Contains("symbolic link to nothing"));
  CHECK_THAT(io::checkInputFile(dir + "/none.png", "image").error().message, Catch::Contains("does not exist"));
  // The readers use it, so a FIFO is refused instead of blocking in open().
  CHECK_THAT(io::readImage(dir + "/f.png").error().message, Catch::Contains("is a FIFO"));
  CHECK_THAT(io::readPly(dir + "/f.png").error().message, Catch::Contains("is a FIFO"));
  CHECK_THAT(io::readTransformFile(dir + "/f.png").error().message, Catch::Contains("is a FIFO"));
}
