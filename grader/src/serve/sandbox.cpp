#include "serve/sandbox.h"

#include <errno.h>
#include <sched.h>
#include <seccomp.h>
#include <sys/socket.h>

#include <cstring>
#include <memory>
#include <string>

namespace grader::serve {
namespace {

// Calls that no part of grading makes, refused outright. (Calls a kernel or libseccomp does not
// know on this machine are left out: seccomp_syscall_resolve_name says so.)
constexpr const char* kRefused[] = {
    // the network (a Unix socket pair made before the filter, and the image writer's socket,
    // stay usable: only new sockets and their addresses are refused)
    "socket", "socketpair", "connect", "bind", "listen", "accept", "accept4",
    // other programs and processes (threads are made with clone and CLONE_THREAD: see below)
    "execve", "execveat", "fork", "vfork",
    // other processes' memory and the debugger's calls
    "ptrace", "process_vm_readv", "process_vm_writev", "kcmp", "pidfd_getfd",
    // the machine: modules, mounts, namespaces, keys, BPF, performance counters
    "init_module", "finit_module", "delete_module", "kexec_load", "kexec_file_load", "mount",
    "umount2", "pivot_root", "chroot", "unshare", "setns", "keyctl", "add_key", "request_key",
    "bpf", "perf_event_open", "userfaultfd", "reboot", "swapon", "swapoff", "acct",
    "open_by_handle_at", "name_to_handle_at", "fanotify_init", "quotactl", "syslog",
    "settimeofday", "clock_settime", "adjtimex", "sethostname", "setdomainname", "iopl", "ioperm",
    "lookup_dcookie", "fsopen", "fsmount", "fspick", "open_tree", "move_mount",
};

}  // namespace

Result<void> enter_sandbox() {
  using Filter = std::unique_ptr<void, decltype(&seccomp_release)>;
  Filter filter(seccomp_init(SCMP_ACT_ALLOW), &seccomp_release);
  if (!filter) return fail(std::string("seccomp is not available (seccomp_init failed)"));
  const uint32_t refuse = SCMP_ACT_ERRNO(EPERM);
  for (const char* name : kRefused) {
    const int call = seccomp_syscall_resolve_name(name);
    if (call == __NR_SCMP_ERROR) continue;
    if (int rc = seccomp_rule_add(filter.get(), refuse, call, 0); rc != 0)
      return fail("seccomp: cannot refuse " + std::string(name) + ": " + std::strerror(-rc));
  }
  // clone: threads only. A new process (no CLONE_THREAD) is refused; clone3, whose flags sit in
  // memory the filter cannot read, answers ENOSYS, and glibc then makes its threads with clone.
  const int clone = seccomp_syscall_resolve_name("clone");
  // The first argument, flags, masked with CLONE_THREAD, equal to 0 (SCMP_A0 spelt out: the
  // macro is a C compound literal).
  const scmp_arg_cmp no_thread{0, SCMP_CMP_MASKED_EQ, CLONE_THREAD, 0};
  if (int rc = seccomp_rule_add_array(filter.get(), refuse, clone, 1, &no_thread); rc != 0)
    return fail("seccomp: cannot limit clone: " + std::string(std::strerror(-rc)));
  const int clone3 = seccomp_syscall_resolve_name("clone3");
  if (clone3 != __NR_SCMP_ERROR)
    if (int rc = seccomp_rule_add(filter.get(), SCMP_ACT_ERRNO(ENOSYS), clone3, 0); rc != 0)
      return fail("seccomp: cannot refuse clone3: " + std::string(std::strerror(-rc)));
  // Every thread, the driver's render threads included, not only this one.
  if (int rc = seccomp_attr_set(filter.get(), SCMP_FLTATR_CTL_TSYNC, 1); rc != 0)
    return fail("seccomp: cannot filter every thread: " + std::string(std::strerror(-rc)));
  if (int rc = seccomp_load(filter.get()); rc != 0)
    return fail("seccomp: the filter could not be loaded: " + std::string(std::strerror(-rc)));
  return {};
}

}  // namespace grader::serve
