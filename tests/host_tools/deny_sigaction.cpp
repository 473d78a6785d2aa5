// deny_sigaction SIGNAL PROGRAM [ARGS...] — runs PROGRAM with sigaction(SIGNAL, ...) failing
// (EPERM), through a seccomp filter: the one way to make a signal handler's installation fail
// for a real, unmodified program. The CLI tests use it to check that `roam stream` and `roam
// drive-sim` refuse to run (exit 2, nothing armed) when their stop signals cannot be caught.
// Exit 125 if the filter cannot be installed (then the test fails: it is not skipped).
#include <linux/filter.h>
#include <linux/seccomp.h>
#include <sys/prctl.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstring>

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: deny_sigaction SIGNAL PROGRAM [ARGS...]\n");
    return 125;
  }
  const unsigned signal = unsigned(std::atoi(argv[1]));
  // The filter is built for the architecture this program runs on, which is the one PROGRAM
  // runs on (execve keeps it): rt_sigaction(signal, ...) fails with EPERM, all else passes.
  sock_filter filter[] = {
      BPF_STMT(BPF_LD | BPF_W | BPF_ABS, offsetof(seccomp_data, nr)),
      BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, __NR_rt_sigaction, 0, 3),
      BPF_STMT(BPF_LD | BPF_W | BPF_ABS, offsetof(seccomp_data, args[0])),
      BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, signal, 0, 1),
      BPF_STMT(BPF_RET | BPF_K, SECCOMP_RET_ERRNO | (EPERM & SECCOMP_RET_DATA)),
      BPF_STMT(BPF_RET | BPF_K, SECCOMP_RET_ALLOW),
  };
  sock_fprog program = {static_cast<unsigned short>(sizeof filter / sizeof filter[0]), filter};
  if (prctl(PR_SET_NO_NEW_PRIVS, 1, 0, 0, 0) != 0 ||
      prctl(PR_SET_SECCOMP, SECCOMP_MODE_FILTER, &program, 0, 0) != 0) {
    std::fprintf(stderr, "deny_sigaction: cannot install the seccomp filter: %s\n", std::strerror(errno));
    return 125;
  }
  execv(argv[2], argv + 2);
  std::fprintf(stderr, "deny_sigaction: cannot run %s: %s\n", argv[2], std::strerror(errno));
  return 125;
}
