// The naive harness's unit of work (`grader bench-render`): a fresh process, context, program and
// mesh for one render, nothing kept.
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "bench/bench.h"
#include "engine/engine.h"
#include "grader/grader.h"
#include "plan/plan.h"
#include "scene/mesh.h"
#include "session/render_store.h"
#include "session/submission_files.h"

namespace grader::bench {

namespace fs = std::filesystem;

int render_one(const std::string& task_name, const std::string& folder, const std::string& setup_label,
               const std::string& pass_name, int resolution, const std::string& out) {
  auto fail = [](const std::string& message) {
    std::cerr << "grader: " << message << "\n";
    return 2;
  };
  auto task = load_task(task_name);
  if (!task) return fail(format_problem(task.error()));
  const int size = resolution > 0 ? resolution : task->resolution;
  const std::vector<plan::Setup> setups = plan::setups(*task, size, size);
  const plan::Setup* setup = nullptr;
  for (const plan::Setup& s : setups)
    if (spec::setup_label(s.name) == setup_label) setup = &s;
  if (setup == nullptr) return fail("no setup '" + setup_label + "' in task " + task->name);
  std::optional<plan::Pass> pass;
  for (const plan::Pass& p : plan::standard_passes(*task))
    if (p.name == pass_name) pass = p;
  if (!pass) return fail("no pass '" + pass_name + "' in task " + task->name);
  std::string sources[2];
  const std::string names[2] = {task->vertex_file, task->fragment_file};
  for (int i = 0; i < 2; ++i) {
    auto text = runner::read_shader_file((fs::path(folder) / names[i]).string(), names[i],
                                         i == 0 ? "vertex" : "fragment", folder);
    if (!text) return fail(text.error().message);
    sources[i] = *text;
  }
  auto engine = engine::Engine::create(engine::Backend::egl);
  if (!engine) return fail(engine.error().message);
  const engine::ProgramBuild build =
      (*engine)->build_program(runner::program_source(*task, sources[0], sources[1]));
  if (!build.linked) return fail("the program does not build");
  Result<scene::Mesh> mesh = scene::build_mesh(task->scenes[setup->scene].mesh);
  if (!mesh) return fail(format_problem(mesh.error()));
  const int mesh_id = (*engine)->upload_mesh(*mesh);
  const Image image = (*engine)->render(build.id, mesh_id, plan::pass_uniforms(*task, *setup, *pass),
                                        setup->width, setup->height);
  std::FILE* file = std::fopen(out.c_str(), "wb");
  if (file == nullptr) return fail("cannot write " + out);
  std::fwrite(image.rgba.data(), sizeof(float), image.rgba.size(), file);
  std::fclose(file);
  return 0;
}

}  // namespace grader::bench
