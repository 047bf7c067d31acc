// The system calls a serve worker may make once its grading sessions are open: everything
// grading needs (memory, threads, files, the pipes to the server) and nothing that reaches
// outside the process: no network, no new programs, no new processes, no other process's memory,
// no kernel modules, mounts or namespaces. A filter of the kernel's (seccomp, through
// libseccomp), on every thread of the process (llvmpipe's render threads run the student's
// shader), that answers EPERM. Where the kernel has no seccomp the worker runs without one and
// says so.
#pragma once

#include "grader/problem.h"

namespace grader::serve {

// Puts the filter on every thread of this process, for good. Returns why it could not.
Result<void> enter_sandbox();

}  // namespace grader::serve
