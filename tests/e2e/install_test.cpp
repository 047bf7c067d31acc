// `cmake --install`: the installed grader finds its tasks, references, samples and images module
// relative to itself, wherever the tree is moved, and never the source tree it was built from.
#include <dlfcn.h>
#include <link.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "command.h"
#include "support/temp_folder.h"

namespace {

namespace fs = std::filesystem;
using grader::testing::run_shell;

class Install : public grader::support::TempFolderTest {
 protected:
};

TEST_F(Install, TheInstalledTreeGradesFromWhereverItIsMoved) {
  const fs::path first = dir_ / "first";
  const auto installed = run_shell(std::string(CMAKE_COMMAND) + " --install " + GRADER_BUILD_DIR +
                                   " --prefix " + first.string());
  ASSERT_EQ(installed.exit_code, 0) << installed.output;
  ASSERT_TRUE(fs::exists(first / "bin/grader"));
  ASSERT_TRUE(fs::exists(first / "share/shader-grader/tasks/phong/task.toml"));
  ASSERT_TRUE(fs::exists(first / "share/shader-grader/reference/phong"));
  ASSERT_TRUE(fs::exists(first / "share/shader-grader/tasks/meshes"));
  ASSERT_TRUE(fs::exists(first / "share/shader-grader/submissions/phong"));
  // Moved, as a package manager or a bundle would place it.
  const fs::path moved = dir_ / "elsewhere" / "grader";
  fs::create_directories(moved.parent_path());
  fs::rename(first, moved);
  const fs::path work = dir_ / "work";  // an empty folder: no tasks/ in sight
  fs::create_directories(work);
  const std::string grader = "cd " + work.string() + " && " + (moved / "bin/grader").string();

  // A task by name, a sample of the installed tree, and the pictures (the images module).
  const fs::path sample = moved / "share/shader-grader/submissions/phong/mistake-diffuse-not-clamped";
  ASSERT_TRUE(fs::is_directory(sample));
  const auto check = run_shell(grader + " check phong " + sample.string() + " --out out");
  EXPECT_EQ(check.exit_code, 1) << check.output;  // the sample's mistake: a fail
  EXPECT_NE(check.output.find("diffuse"), std::string::npos) << check.output;
  EXPECT_TRUE(fs::exists(work / "out/report.json"));
  bool pictures = false;
  for (const auto& entry : fs::recursive_directory_iterator(work / "out"))
    pictures = pictures || entry.path().extension() == ".png";
  EXPECT_TRUE(pictures) << "no picture written: the images module was not found";

  // Where it looks for a task it does not have: the moved tree, not the source tree.
  const auto missing = run_shell(grader + " check no-such-task " + sample.string());
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_NE(missing.output.find((moved / "share/shader-grader/tasks").string()), std::string::npos)
      << missing.output;
  EXPECT_EQ(missing.output.find(std::string(GRADER_SOURCE_DIR) + "/tasks"), std::string::npos)
      << missing.output;

  // Every shipped task is listed, and the samples verify there.
  const auto verify = run_shell(grader + " verify ambient");
  EXPECT_EQ(verify.exit_code, 0) << verify.output;
}

// scripts/check-portable, which every bundle passes (scripts/bundle), fails on what a bundle must
// not hold: this build's grader links libstdc++ and toml++ from the system.
TEST_F(Install, CheckPortableNamesWhatTiesAProgramToThisMachine) {
  const std::string script = std::string(GRADER_SOURCE_DIR) + "/scripts/check-portable ";
  fs::create_directories(dir_ / "tree" / "bin");
  fs::copy_file(GRADER_BINARY, dir_ / "tree" / "bin" / "grader");
  const auto tied = run_shell(script + (dir_ / "tree").string());
  EXPECT_EQ(tied.exit_code, 1) << tied.output;
  EXPECT_NE(tied.output.find("links libstdc++.so.6, which is not glibc or EGL"), std::string::npos)
      << tied.output;
  EXPECT_NE(tied.output.find("libtomlplusplus"), std::string::npos) << tied.output;
  fs::create_directories(dir_ / "empty");
  const auto empty = run_shell(script + (dir_ / "empty").string());
  EXPECT_EQ(empty.exit_code, 1);
  EXPECT_NE(empty.output.find("no ELF file"), std::string::npos) << empty.output;
}

// OSMesa is loaded at run time, only for `--backend osmesa` (docs/platform.md section 2): Mesa
// removed it after 25.0, so the grader must not need it to start.
TEST_F(Install, TheGraderDoesNotLinkOsmesa) {
  if (run_shell("command -v readelf").exit_code != 0) GTEST_SKIP() << "readelf (binutils) is not installed";
  const auto dynamic = run_shell("readelf -d " + std::string(GRADER_BINARY));
  ASSERT_EQ(dynamic.exit_code, 0) << dynamic.output;
  EXPECT_NE(dynamic.output.find("Shared library: [libEGL.so.1]"), std::string::npos) << dynamic.output;
  EXPECT_EQ(dynamic.output.find("libOSMesa"), std::string::npos) << dynamic.output;
}

// Where libOSMesa is not installed, `check` grades with EGL (the default) and `--backend osmesa`
// says what is missing, with the exit code of "no rendering backend". The library is hidden by
// mounting an empty file over it in a private mount namespace, which needs root (as in CI).
TEST_F(Install, WithoutOsmesaEglGradesAndOsmesaSaysWhatIsMissing) {
  void* handle = dlopen("libOSMesa.so.8", RTLD_LAZY | RTLD_LOCAL);
  if (handle == nullptr) GTEST_SKIP() << "libOSMesa.so.8 is not installed here: nothing to hide";
  link_map* map = nullptr;
  ASSERT_EQ(dlinfo(handle, RTLD_DI_LINKMAP, &map), 0) << dlerror();
  const fs::path library = fs::canonical(map->l_name);  // the file behind every name of it
  const fs::path empty = dir_ / "empty";
  std::ofstream(empty).close();
  const std::string hidden = "unshare --mount --propagation private sh -c 'mount --bind \"" + empty.string() +
                             "\" \"" + library.string() + "\" && test ! -s \"" + library.string() + "\" && ";
  const auto probe = run_shell(hidden + "true'");
  if (probe.exit_code != 0)
    GTEST_SKIP() << "cannot hide " << library << " in a private mount namespace (needs root): " << probe.output;

  const std::string check = std::string(GRADER_BINARY) + " check phong \"" + GRADER_SOURCE_DIR +
                            "/submissions/phong/reference\"";
  const auto egl = run_shell(hidden + check + "'");
  EXPECT_EQ(egl.exit_code, 0) << egl.output;
  const auto osmesa = run_shell(hidden + check + " --backend osmesa'");
  EXPECT_EQ(osmesa.exit_code, 2) << osmesa.output;
  EXPECT_NE(osmesa.output.find("the OSMesa backend needs libOSMesa (Debian package libosmesa6), which is not "
                               "installed here; use --backend egl (the default)"),
            std::string::npos)
      << osmesa.output;
  // and no hint about memory limits, which have nothing to do with it
  EXPECT_EQ(osmesa.output.find("--memory-mb"), std::string::npos) << osmesa.output;
}

}  // namespace
