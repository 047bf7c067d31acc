// tinyobjloader's implementation, compiled into a portable grader (GRADER_PORTABLE in
// CMakeLists.txt) instead of linking Debian's shared library.
#define TINYOBJLOADER_IMPLEMENTATION
#include <tiny_obj_loader.h>
