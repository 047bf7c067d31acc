#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "grader/grader.h"
#include "report/json.h"
#include "session/render_cache.h"
#include "session/session.h"
#include "support/temp_folder.h"

namespace grader::runner {
namespace {

namespace fs = std::filesystem;

class RenderCacheTest : public grader::support::TempFolderTest {
 protected:
  void SetUp() override {
    grader::support::TempFolderTest::SetUp();
    fs::remove_all(dir_);  // the cache makes its own folder
  }
  // The one entry the cache holds.
  fs::path only_entry() const {
    fs::path file;
    for (const auto& entry : fs::recursive_directory_iterator(dir_))
      if (entry.is_regular_file()) file = entry.path();
    return file;
  }
};

Image sample_image() {
  Image image(4, 3);
  for (std::size_t i = 0; i < image.rgba.size(); ++i) image.rgba[i] = static_cast<float>(i) * 0.25f - 1.0f;
  image.rgba[5] = std::nanf("");
  image.covered[2] = image.covered[7] = 1;
  return image;
}

TEST(CacheKeyTest, ChangesWithEveryInput) {
  const scene::Mesh mesh = scene::make_sphere(6, 4);
  const UniformSet uniforms = {{"uKd", glm::vec3(0.5f)}, {"uShininess", 8.0f}};
  const std::string base = CacheKey().add("vs").add(mesh).add(uniforms).add(std::int64_t{64}).hex();
  EXPECT_EQ(base, CacheKey().add("vs").add(mesh).add(uniforms).add(std::int64_t{64}).hex());
  EXPECT_NE(base, CacheKey().add("vs ").add(mesh).add(uniforms).add(std::int64_t{64}).hex());
  EXPECT_NE(base,
            CacheKey().add("vs").add(scene::make_sphere(6, 5)).add(uniforms).add(std::int64_t{64}).hex());
  UniformSet other = uniforms;
  set_uniform(other, "uShininess", 8.0001f);
  EXPECT_NE(base, CacheKey().add("vs").add(mesh).add(other).add(std::int64_t{64}).hex());
  EXPECT_NE(base, CacheKey().add("vs").add(mesh).add(uniforms).add(std::int64_t{65}).hex());
  // Parts do not run into each other.
  EXPECT_NE(CacheKey().add("ab").add("c").hex(), CacheKey().add("a").add("bc").hex());
  EXPECT_EQ(base.size(), 32u);
}

TEST_F(RenderCacheTest, AnImageComesBackBitForBitNanIncluded) {
  RenderCache cache(dir_.string());
  const CacheKey key = CacheKey().add("image");
  EXPECT_FALSE(cache.load_image(key).has_value());
  const Image image = sample_image();
  cache.store_image(key, image);
  const std::optional<Image> back = cache.load_image(key);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->width, 4);
  EXPECT_EQ(back->height, 3);
  EXPECT_EQ(std::memcmp(back->rgba.data(), image.rgba.data(), image.rgba.size() * sizeof(float)), 0);
  EXPECT_EQ(back->covered, image.covered);
  EXPECT_EQ(cache.hits(), 1u);
  EXPECT_EQ(cache.misses(), 1u);
}

TEST_F(RenderCacheTest, ADamagedEntryIsAMissNotACrash) {
  RenderCache cache(dir_.string());
  const CacheKey key = CacheKey().add("damaged");
  cache.store_image(key, sample_image());
  const fs::path file = only_entry();
  ASSERT_FALSE(file.empty());
  fs::resize_file(file, fs::file_size(file) / 2);
  EXPECT_FALSE(cache.load_image(key).has_value());
  std::ofstream(file, std::ios::trunc) << "not an image";
  EXPECT_FALSE(cache.load_image(key).has_value());
  cache.store_image(key, sample_image());  // rewritten whole
  EXPECT_TRUE(cache.load_image(key).has_value());
}

// A hit marks its entry used (for trim) only when the mark is an hour old: reading the cache
// does not write to the disk on every hit.
TEST_F(RenderCacheTest, AHitRenewsItsEntryAtMostOnceAnHour) {
  RenderCache cache(dir_.string());
  const CacheKey key = CacheKey().add("renewed");
  cache.store_image(key, sample_image());
  const fs::path file = only_entry();
  ASSERT_FALSE(file.empty());
  const auto now = fs::file_time_type::clock::now();
  fs::last_write_time(file, now - std::chrono::minutes(10));
  ASSERT_TRUE(cache.load_image(key).has_value());
  EXPECT_LT(fs::last_write_time(file), now - std::chrono::minutes(9));
  fs::last_write_time(file, now - std::chrono::hours(2));
  ASSERT_TRUE(cache.load_image(key).has_value());
  EXPECT_GT(fs::last_write_time(file), now - std::chrono::minutes(1));
}

TEST_F(RenderCacheTest, OffMeansNothingIsWritten) {
  RenderCache cache("");
  EXPECT_FALSE(cache.enabled());
  cache.store_image(CacheKey().add("x"), sample_image());
  EXPECT_FALSE(cache.load_image(CacheKey().add("x")).has_value());
  EXPECT_FALSE(fs::exists(dir_));
}

TEST_F(RenderCacheTest, ParallelWritersLeaveOneWholeEntry) {
  const CacheKey key = CacheKey().add("parallel");
  std::vector<pid_t> children;
  for (int i = 0; i < 6; ++i) {
    const pid_t child = fork();
    if (child == 0) {
      RenderCache cache(dir_.string());
      for (int k = 0; k < 50; ++k) cache.store_image(key, sample_image());
      _exit(0);
    }
    children.push_back(child);
  }
  for (pid_t child : children) waitpid(child, nullptr, 0);
  RenderCache cache(dir_.string());
  EXPECT_TRUE(cache.load_image(key).has_value());
  std::size_t files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(dir_)) files += entry.is_regular_file() ? 1 : 0;
  EXPECT_EQ(files, 1u);  // no temporary file left behind
}

TEST_F(RenderCacheTest, ASecondSessionRendersOnlyTheSubmissionAndReportsTheSame) {
  auto task = load_task("phong");
  ASSERT_TRUE(task.has_value());
  CheckOptions options;
  options.cache_dir = dir_.string();
  const Submission submission{
      std::string(GRADER_SOURCE_DIR) + "/submissions/phong/mistake-specular-not-gated", "", ""};
  auto first = Session::open(*task, options);
  ASSERT_TRUE(first.has_value());
  const Report cold = (*first)->check(submission);
  auto second = Session::open(*task, options);
  ASSERT_TRUE(second.has_value());
  const Report warm = (*second)->check(submission);
  EXPECT_GT((*second)->cache().hits(), 0u);
  EXPECT_LT(warm.renders, cold.renders);
  // Only the submission's own passes are rendered: five per setup, none of the reference.
  EXPECT_EQ(warm.renders, 5 * warm.scenes.size());
  nlohmann::json a = report::to_json(cold), b = report::to_json(warm);
  for (nlohmann::json* j : {&a, &b}) {
    j->erase("timing");
  }
  EXPECT_EQ(a, b);
}

}  // namespace
}  // namespace grader::runner

namespace grader::runner {
namespace {

TEST_F(RenderCacheTest, TrimRemovesTheEntriesUsedLongestAgo) {
  RenderCache cache(dir_.string());
  const Image image = sample_image();
  std::vector<CacheKey> keys;
  for (int i = 0; i < 8; ++i) {
    keys.push_back(CacheKey().add(std::int64_t{i}));
    cache.store_image(keys.back(), image);
  }
  // Age them: entry i was used i hours ago; then entry 7, the oldest, is used again now.
  const auto now = fs::file_time_type::clock::now();
  std::uintmax_t one = 0;
  for (const auto& entry : fs::recursive_directory_iterator(dir_)) {
    if (!entry.is_regular_file()) continue;
    one = entry.file_size();
    for (int i = 0; i < 8; ++i)
      if (entry.path().filename().string().starts_with(keys[static_cast<std::size_t>(i)].hex()))
        fs::last_write_time(entry.path(), now - std::chrono::hours(i + 1));
  }
  ASSERT_TRUE(cache.load_image(keys[7]).has_value());
  // Room for four entries: trimmed to three (three quarters), the least recently used go.
  EXPECT_EQ(cache.trim(4 * one), 5u);
  EXPECT_TRUE(cache.load_image(keys[7]).has_value());
  EXPECT_TRUE(cache.load_image(keys[0]).has_value());
  EXPECT_TRUE(cache.load_image(keys[1]).has_value());
  EXPECT_FALSE(cache.load_image(keys[6]).has_value());
  EXPECT_FALSE(cache.load_image(keys[2]).has_value());
  // Within the hour it does not scan again.
  for (int i = 0; i < 8; ++i) cache.store_image(CacheKey().add(std::int64_t{100 + i}), image);
  EXPECT_EQ(cache.trim(one), 0u);
}

}  // namespace
}  // namespace grader::runner
