// Tests for frontend/mutants: every mutant of a reference is the reference with one change,
// found on the syntax tree, and compiles; each operator finds its sites.
#include "frontend/mutants.h"

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "grader/grader.h"
#include "support/files.h"

using grader::support::read_file;

namespace grader::frontend {
namespace {

// The one region where two texts differ: [begin, end_a) in a, [begin, end_b) in b.
struct Difference {
  std::size_t begin = 0, end_a = 0, end_b = 0;
};
Difference difference(const std::string& a, const std::string& b) {
  std::size_t begin = 0;
  while (begin < a.size() && begin < b.size() && a[begin] == b[begin]) ++begin;
  std::size_t ta = a.size(), tb = b.size();
  while (ta > begin && tb > begin && a[ta - 1] == b[tb - 1]) --ta, --tb;
  return {begin, ta, tb};
}

struct Reference {
  spec::Task task;
  ShaderFile vertex, fragment;
};

Reference reference_of(const std::string& task_name) {
  Result<spec::Task> task = load_task(task_name);
  EXPECT_TRUE(task.has_value()) << format_problem(task.error());
  Reference r{*task, {}, {}};
  r.vertex = {task->vertex_file, read_file(task->reference_dir + "/" + task->vertex_file)};
  r.fragment = {task->fragment_file, read_file(task->reference_dir + "/" + task->fragment_file)};
  return r;
}

TEST(Mutants, EachIsTheReferenceWithOneChangeAndCompiles) {
  for (const char* name :
       {"phong", "gouraud", "spot", "flat"}) {  // flat: derivatives stay in the fragment stage
    SCOPED_TRACE(name);
    const Reference r = reference_of(name);
    const std::vector<Mutant> mutants = generate_mutants(r.vertex, r.fragment, r.task.interface);
    ASSERT_GT(mutants.size(), 30u);
    std::set<std::string> distinct;
    for (const Mutant& m : mutants) {
      SCOPED_TRACE(m.description());
      EXPECT_TRUE(distinct.insert(m.vertex + '\0' + m.fragment).second) << "a mutant twice";
      const Analysis a = analyze({r.vertex.name, m.vertex}, {r.fragment.name, m.fragment});
      EXPECT_TRUE(a.linked) << (a.diagnostics.empty() ? "" : a.diagnostics.front().message);
      if (m.op == MutationOperator::move_to_vertex) {
        // The call is gone from the fragment stage and is what the vertex stage hands on.
        EXPECT_EQ(m.after, "grader_moved");
        EXPECT_NE(m.vertex.find("grader_moved = " + m.before + ";"), std::string::npos) << m.vertex;
        // declared after #version: "in vec3 grader_moved;"
        const std::size_t declared = m.fragment.find('\n') + 1;
        const std::string declaration =
            m.fragment.substr(declared, m.fragment.find('\n', declared) - declared);
        EXPECT_EQ(declaration.rfind("in ", 0), 0u) << declaration;
        EXPECT_TRUE(declaration.ends_with(" grader_moved;")) << declaration;
        const Difference d = difference(r.fragment.text, m.fragment);
        EXPECT_NE(m.fragment.substr(d.begin, d.end_b - d.begin).find("grader_moved"), std::string::npos);
        continue;
      }
      const std::string& original = m.stage == 0 ? r.vertex.text : r.fragment.text;
      const std::string& changed = m.stage == 0 ? m.vertex : m.fragment;
      EXPECT_EQ(m.stage == 0 ? m.fragment : m.vertex, m.stage == 0 ? r.fragment.text : r.vertex.text);
      // One contiguous change, which is the one described.
      const Difference d = difference(original, changed);
      EXPECT_NE(original, changed);
      EXPECT_NE(m.before.find(original.substr(d.begin, d.end_a - d.begin)), std::string::npos);
      EXPECT_NE(m.after.find(changed.substr(d.begin, d.end_b - d.begin)), std::string::npos);
    }
  }
}

TEST(Mutants, PhongHasEveryOperatorAtItsSites) {
  const Reference r = reference_of("phong");
  std::map<MutationOperator, std::vector<std::string>> by_operator;
  for (const Mutant& m : generate_mutants(r.vertex, r.fragment, r.task.interface))
    by_operator[m.op].push_back(m.before + " -> " + m.after);
  for (MutationOperator op : all_operators()) EXPECT_FALSE(by_operator[op].empty()) << operator_name(op);
  const auto has = [&](MutationOperator op, const std::string& change) {
    const std::vector<std::string>& list = by_operator[op];
    return std::find(list.begin(), list.end(), change) != list.end();
  };
  EXPECT_TRUE(has(MutationOperator::drop_clamp, "max(nDotL, 0.0) -> nDotL"));
  EXPECT_TRUE(has(MutationOperator::drop_normalize, "normalize(vNormal) -> (vNormal)"));
  EXPECT_TRUE(has(MutationOperator::reflect_sign, "-l -> l"));
  EXPECT_TRUE(has(MutationOperator::swap_uniform, "uKd -> uKa"));
  EXPECT_TRUE(has(MutationOperator::swap_uniform, "uLightDiffuse -> uLightSpecular"));
  EXPECT_FALSE(has(MutationOperator::swap_uniform, "uKd -> uLightDiffuse"));  // another kind of role
  EXPECT_TRUE(has(MutationOperator::uniform_constant, "uKa -> vec3(0.5)"));
  EXPECT_TRUE(has(MutationOperator::drop_summand, "specular -> vec3(0.0)"));
  EXPECT_TRUE(has(MutationOperator::scale_term, "diffuse -> (0.75 * diffuse)"));
  EXPECT_TRUE(has(MutationOperator::replace_exponent, "uShininess -> 1.0"));
  // The normal and the view vector computed per vertex; the light's direction reads no vertex
  // output, so moving it would change nothing.
  EXPECT_TRUE(has(MutationOperator::move_to_vertex, "normalize(vNormal) -> grader_moved"));
  EXPECT_TRUE(has(MutationOperator::move_to_vertex, "normalize(-vPosition) -> grader_moved"));
  EXPECT_FALSE(has(MutationOperator::move_to_vertex, "normalize(-uLightDirection) -> grader_moved"));
  EXPECT_EQ(by_operator[MutationOperator::move_to_vertex].size(), 2u);
}

// In another course's names: struct members and the same role of two lights.
TEST(Mutants, SwapsStructMembersAndTheLightsOfASetup) {
  const Reference r = reference_of(std::string(GRADER_SOURCE_DIR) + "/tests/data/course-world");
  std::set<std::string> swaps;
  for (const Mutant& m : generate_mutants(r.vertex, r.fragment, r.task.interface))
    if (m.op == MutationOperator::swap_uniform) swaps.insert(m.before + " -> " + m.after);
  EXPECT_TRUE(swaps.contains("material.ambient -> material.diffuse")) << swaps.size();
  EXPECT_TRUE(swaps.contains("uLamp.diffuse -> uSun.diffuse"));
  EXPECT_TRUE(swaps.contains("uSun.specular -> uLamp.specular"));
}

// Uniforms declared as members of a block without an instance name are the stage's uniforms
// too: swapped with one another (glslang's tree named such a block "anon@0", and the generator
// that walked it missed these swaps).
TEST(Mutants, SwapsTheMembersOfAUniformBlockWithoutAnInstanceName) {
  Reference r = reference_of("phong");
  const std::string declared = "uniform vec3 uKa;         // material ambient reflectance k_a\n"
                               "uniform vec3 uKd;         // material diffuse reflectance k_d\n"
                               "uniform vec3 uKs;         // material specular reflectance k_s\n";
  const std::size_t at = r.fragment.text.find(declared);
  ASSERT_NE(at, std::string::npos) << "phong's reference changed: update this test";
  r.fragment.text.replace(at, declared.size(), "layout(std140) uniform Material { vec3 uKa; vec3 uKd; vec3 uKs; };\n");
  std::set<std::string> swaps;
  for (const Mutant& m : generate_mutants(r.vertex, r.fragment, r.task.interface))
    if (m.op == MutationOperator::swap_uniform) swaps.insert(m.before + " -> " + m.after);
  EXPECT_TRUE(swaps.contains("uKd -> uKa")) << ::testing::PrintToString(swaps);
  EXPECT_TRUE(swaps.contains("uKa -> uKs"));
  EXPECT_TRUE(swaps.contains("uLightDiffuse -> uLightSpecular"));
}

}  // namespace
}  // namespace grader::frontend
