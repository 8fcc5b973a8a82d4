// Files that are not regular files, for tests of readers and writers that must refuse them.
#pragma once

#include <string>

namespace af::test {

// A Unix domain socket file at `path` (bound, then closed: the file stays). False on failure,
// e.g. a path longer than sockaddr_un holds (about 107 bytes).
bool makeSocketFile(const std::string& path);

}  // namespace af::test
