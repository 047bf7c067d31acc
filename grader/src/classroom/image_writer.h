// The process that writes the image files of every worker of a `grade` run. Writing a PNG
// needs the OpenImageIO module, about 120 MB resident once loaded (report/images.h); loaded
// in one process for the whole run, it costs that once instead of once per worker. Workers
// send it their files over a Unix socket (report::set_image_encoder), and it answers each; a
// picture kept in memory (report::png_bytes, for `serve`) it encodes and sends back instead.
#pragma once

#include <sys/types.h>

#include <expected>
#include <memory>
#include <string>

#include "grader/problem.h"

namespace grader::runner {

class ImageWriter {
 public:
  // Forks the writer. Call it while this process runs no other thread and holds no GL context.
  static Result<std::unique_ptr<ImageWriter>> start();
  ~ImageWriter();  // ends the writer (after the workers, whose files it writes)
  ImageWriter(const ImageWriter&) = delete;
  ImageWriter& operator=(const ImageWriter&) = delete;

  // In a worker: from now on this process's image files are written by the writer (through
  // report::set_image_encoder), and its in-memory PNGs are encoded there and their bytes sent
  // back (report::set_png_encoder). False when it cannot be reached; they are then encoded
  // here, as without a writer.
  bool use() const;
  // The same in a program of its own (a `serve` worker), which knows the writer by its name.
  static bool use(const std::string& name);
  const std::string& name() const { return name_; }

 private:
  ImageWriter(pid_t pid, int listener, std::string name)
      : pid_(pid), listener_(listener), name_(std::move(name)) {}
  pid_t pid_;
  int listener_;
  std::string name_;  // the abstract socket's name
};

}  // namespace grader::runner
