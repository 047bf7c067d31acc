// What a portable grader (GRADER_PORTABLE) defines itself so that it needs no newer glibc than
// Ubuntu 22.04's 2.35: GCC 12's static libstdc++ draws std::random_device's numbers from
// arc4random, which glibc has only since 2.36. This one reads the kernel's generator, as
// glibc's own does; the linker takes it instead of glibc's.
#include <sys/random.h>

#include <cerrno>
#include <cstdint>
#include <cstdlib>

extern "C" std::uint32_t arc4random() {
  std::uint32_t value = 0;
  while (getrandom(&value, sizeof value, 0) != static_cast<ssize_t>(sizeof value))
    if (errno != EINTR && errno != EAGAIN) std::abort();  // no kernel generator: glibc aborts too
  return value;
}
