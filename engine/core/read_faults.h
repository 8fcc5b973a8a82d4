// Injected file-read failures for the reliability tests (issue 7): when armed, the N-th file
// read from now fails as a failing disk or a dropped network share would (EIO). Every reader
// calls checkInjectedReadFault before each read of a file's bytes, so a test can walk the fault
// through all of a reader's reads and check that each surfaces as an IoError naming the file.
// Disarmed (the default), a check is one relaxed atomic load.
#pragma once

#include <string>

#include "core/result.h"

namespace af {

// Arms the countdown: the readsFromNow-th check from now fails (1 = the next); 0 disarms.
void injectReadFaultAfter(int readsFromNow);
// IoError "'path': read failed: Input/output error (injected fault)" when the fault is due.
Status checkInjectedReadFault(const std::string& path);

}  // namespace af
