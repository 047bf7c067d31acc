// Image files of the renders (--out), in a folder or in memory: what a person looks at to see
// a lighting mistake. OpenImageIO lives in a module loaded only here (it costs ~0.4 s of
// start-up per process).
#pragma once

#include <array>
#include <expected>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "judge/judge.h"

namespace grader::report {

// Where the images of one pass of one setup are, relative to the output folder:
// "<scene>-<light>/<pass>_<kind>.<ext>", kind one of "reference", "submission", "difference"
// (the heat map), "tolerance". Every writer and reader of these files goes through here.
std::string image_path(const spec::SetupName& setup, const std::string& pass, const std::string& kind,
                       const std::string& extension = "png");

struct ImageOptions {
  std::vector<spec::SetupName> setups;  // the setups to write; empty: every setup
  std::vector<std::string> passes;      // the passes to write ("full", "specular", ...); empty: every pass
  bool exr = false;                     // float EXR of the renders and tolerances as well
  // The passes whose pixels a page reads out under the pointer: for each, the script
  // pixel_data_path names, beside the images.
  std::vector<std::pair<spec::SetupName, std::string>> readout;
};

// "<scene>-<light>/<pass>_pixels.js": a script that adds the pass's pixels, as the pictures
// show them, to window.graderPixels["<scene>-<light>/<pass>"] = {w, h, z}. z: base64 of the
// zlib stream (RFC 1950, what a browser's DecompressionStream("deflate") reads) of
// kPixelPlanes planes of w * h bytes, rows from the top: the reference's red, green, blue and
// state, the submission's four likewise, the tolerance. A colour is in 1/255 steps (0 where
// nothing is covered); a state is 255 (covered), 1 (NaN or infinity) or 0 (not covered); the
// tolerance is in 1/1020 steps, 255 for 0.25 or more. Each row of each plane is stored as
// differences (mod 256) from the byte on its left, the first byte as it is. A page that is
// opened from a folder can read no picture's pixels (file:// pictures are another origin), so
// it reads these; the HTML's readout script unpacks them.
inline constexpr std::size_t kPixelPlanes = 9;
std::string pixel_data_path(const spec::SetupName& setup, const std::string& pass);
std::string pixel_data_key(const spec::SetupName& setup, const std::string& pass);
// That script for one pass, with the tolerance image it was judged with (write_renders writes it).
Result<std::string> pixel_data_script(const spec::SetupName& setup, const judge::PassRender& pass,
                                      const std::vector<float>& tolerance);

// The passes whose pixels a report reads out under the pointer, from its findings: for each
// error finding with a scene, that setup's whole picture and, for a lighting term, the term
// alone (what the HTML's findings show). The session writes their pixel scripts and the page
// offers the readout on exactly these.
std::vector<std::pair<spec::SetupName, std::string>> readout_passes(const std::vector<Finding>& findings);

// Where write_renders puts its files, each named by its path relative to the report
// (image_path, pixel_data_path): a folder (FolderFiles: `check --out`, `grade`) or memory
// (MemoryFiles: `serve`, whose uploads never touch the disk).
class RenderSink {
 public:
  virtual ~RenderSink() = default;
  // One picture, RGB floats as encode_image takes them, its format from the path's extension.
  virtual Result<void> image(const std::string& path, int width, int height,
                             const std::vector<float>& rgb) = 0;
  // One text file (a pixels script).
  virtual Result<void> text(const std::string& path, const std::string& content) = 0;
};

// The files in the folder `dir` (its folders made as they are needed), each whole or not at
// all: the pictures through write_image, the scripts through write_file_atomically.
class FolderFiles final : public RenderSink {
 public:
  explicit FolderFiles(std::string dir) : dir_(std::move(dir)) {}
  Result<void> image(const std::string& path, int width, int height, const std::vector<float>& rgb) override;
  Result<void> text(const std::string& path, const std::string& content) override;

 private:
  std::string dir_;
};

// The files in memory, relative path -> bytes; nothing is written anywhere. A PNG is encoded
// by png_bytes, the bytes FolderFiles writes for the same image. An EXR is refused: a page
// shows none, and serve asks for PNG only.
class MemoryFiles final : public RenderSink {
 public:
  Result<void> image(const std::string& path, int width, int height, const std::vector<float>& rgb) override;
  Result<void> text(const std::string& path, const std::string& content) override;
  const std::map<std::string, std::string>& files() const { return files_; }
  // The bytes of the file at `path`, or nullptr when there is none.
  const std::string* find(const std::string& path) const;

 private:
  std::map<std::string, std::string> files_;
};

// For each setup and pass: the reference and the submission (PNG, clamped as a display shows
// them), the difference heat map of the comparison that judged it (difference_heat_map) and
// the tolerance image (tolerance_picture); with `exr`, the renders and the tolerance as float
// EXR too, NaN and Inf kept. `judgements` are judge_setup's, in the order of `renders`; the
// tolerance image is the one the pass kept when it was judged (judge::PassRender::tolerance).
// Returns the setups written and, of those, the passes with a difference picture.
struct WrittenImages {
  std::vector<spec::SetupName> setups;
  std::vector<std::pair<spec::SetupName, std::string>> passes;
};
Result<WrittenImages> write_renders(RenderSink& files, const spec::Task& task,
                                    const std::vector<judge::SetupRenders>& renders,
                                    const std::vector<judge::SetupJudgement>& judgements,
                                    const ImageOptions& options);
// The same into the folder `dir` (FolderFiles).
Result<WrittenImages> write_renders(const std::string& dir, const spec::Task& task,
                                    const std::vector<judge::SetupRenders>& renders,
                                    const std::vector<judge::SetupJudgement>& judgements,
                                    const ImageOptions& options);

// The heat map's colours, which the HTML key shows too. Each stays distinct from every other
// for a viewer with protanopia or deuteranopia as well (tests/report/html_test.cpp simulates
// both): no green, no yellow beside orange.
using Rgb = std::array<float, 3>;
inline constexpr Rgb kHeatEmpty{0.08f, 0.08f, 0.08f};      // no object in either render
inline constexpr Rgb kHeatMatchDark{0.15f, 0.15f, 0.15f};  // a match: the reference, dimmed,
inline constexpr Rgb kHeatMatchLight{0.5f, 0.5f, 0.5f};    //   from its darkest to its lightest
inline constexpr Rgb kHeatBrighter{1.0f, 0.6f, 0.2f};      // yours brighter, just beyond tolerance,
inline constexpr Rgb kHeatMuchBrighter{0.8f, 0.0f, 0.0f};  //   to 16 times beyond it
inline constexpr Rgb kHeatDarker{0.45f, 0.8f, 1.0f};       // yours darker, likewise
inline constexpr Rgb kHeatMuchDarker{0.0f, 0.15f, 0.85f};
inline constexpr Rgb kHeatNonFinite{1.0f, 1.0f, 1.0f};  // NaN or infinity: white
inline constexpr Rgb kHeatMisplaced{0.5f, 0.0f, 0.5f};  // covered by one render only: purple
// "#rrggbb", for the key.
std::string css_colour(const Rgb& colour);

// The heat map, RGB rows from the top. Where the pixel matched: the reference, dimmed to grey,
// so the object shows where it is. Where it failed: orange to deep red where the submission
// is brighter than the reference, light to deep blue where it is darker, deeper the further
// beyond the tolerance (1x to 16x and more, `excess` of judge::Comparison); NaN or Inf: white;
// covered by one render only (the object is not where it should be): purple.
std::vector<float> difference_heat_map(const Image& reference, const Image& submission,
                                       const std::vector<float>& excess);

// The tolerance image as a picture: black is the tightest tolerance, white 0.25 or more (a
// square-root scale, so the narrow bands where it opens show).
std::vector<float> tolerance_picture(const std::vector<float>& tolerance);

// One image: RGB float data, 3 channels per pixel, rows from the top; ".png" clamps to [0,1]
// and writes 8 bits, ".exr" keeps floats, NaN and Inf included. Encodes it to `path` here,
// through the OpenImageIO module.
Result<void> encode_image(const std::string& path, int width, int height, const std::vector<float>& rgb);

// What write_image encodes its files through: encode_image unless set otherwise. `grade` sets
// one in each worker that has the one writer process encode them (classroom/image_writer.h), so
// the module (about 120 MB resident, 260 libraries) is loaded once, not in every worker.
using ImageEncoder = std::function<Result<void>(const std::string& path, int width, int height,
                                                const std::vector<float>& rgb)>;
// Sets it for this process; an empty one: encode_image again.
void set_image_encoder(ImageEncoder encoder);

// One image file (as encode_image), written whole or not at all: encoded to a temporary
// through the encoder, then renamed.
Result<void> write_image(const std::string& path, int width, int height, const std::vector<float>& rgb);

// One image as the bytes of a PNG file, encoded here, into memory, through the OpenImageIO
// module: the bytes encode_image writes to a ".png" path for the same image (one encoder, the
// same settings), and no file is opened for them.
Result<std::string> encode_png(int width, int height, const std::vector<float>& rgb);

// What png_bytes encodes through: encode_png unless set otherwise (as set_image_encoder for
// files; classroom/image_writer.h sets both in a process whose images the writer encodes).
using PngEncoder = std::function<Result<std::string>(int width, int height, const std::vector<float>& rgb)>;
// Sets it for this process; an empty one: encode_png again.
void set_png_encoder(PngEncoder encoder);

// One image's PNG bytes (as encode_png), through the encoder set.
Result<std::string> png_bytes(int width, int height, const std::vector<float>& rgb);

}  // namespace grader::report
