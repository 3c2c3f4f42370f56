// Pattern materials: the course's checkerboard, noise, marble and wood weights against their
// formulas (computed here from the reference noise), nested patterns, the mix invariants, the
// readers' checks, and the JSON material keys with their located errors.
#include "render/material.h"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "csg/base/input_error.h"
#include "perlin_reference.h"
#include "render/located_errors.h"
#include "render/readers/scene_json.h"
#include "scratch_files.h"

namespace csgrt {
namespace {

using Reference = testing::ImprovedNoiseReference;

Material Plain(const std::string& name, double grey) {
  Material m;
  m.name = name;
  m.diffuse = Vec3::Constant(grey);
  return m;
}

Material Pattern(Material::Pattern kind, int first, int second, const Transform& t = {}) {
  Material m;
  m.pattern = kind;
  m.first = first;
  m.second = second;
  m.patternFromWorld = t;
  return m;
}

// The weight of each plain material in a mix, 0 where it is absent.
double WeightOf(const MaterialMix& mix, int index) {
  double w = 0;
  for (int i = 0; i < mix.count; ++i)
    if (mix.index[i] == index) w += mix.weight[i];
  return w;
}

void ExpectValidMix(const std::vector<Material>& ms, const MaterialMix& mix) {
  ASSERT_GE(mix.count, 1);
  ASSERT_LE(mix.count, kMaxMaterialMix);
  double sum = 0;
  for (int i = 0; i < mix.count; ++i) {
    EXPECT_GT(mix.weight[i], 0);
    EXPECT_LE(mix.weight[i], 1 + 1e-15);
    EXPECT_FALSE(ms[mix.index[i]].IsPattern());
    for (int j = 0; j < i; ++j) EXPECT_NE(mix.index[i], mix.index[j]);
    sum += mix.weight[i];
  }
  EXPECT_NEAR(sum, 1, 1e-14);
}

double Clamp01(double v) { return std::min(1.0, std::max(0.0, v)); }

// ---- checkerboard -------------------------------------------------------------------------------

// The cell parity by whole-number arithmetic, for the small coordinates used here.
int Parity(const Vec3& p) {
  const int64_t s = static_cast<int64_t>(std::floor(p.x())) +
                    static_cast<int64_t>(std::floor(p.y())) +
                    static_cast<int64_t>(std::floor(p.z()));
  return static_cast<int>(s & 1);
}

TEST(Checkerboard, ParityAroundCellBoundaries) {
  const std::vector<Material> ms = {Plain("a", 1), Plain("b", 0),
                                    Pattern(Material::Pattern::kCheckerboard, 0, 1)};
  const double below = std::nextafter(1.0, 0.0), above = std::nextafter(1.0, 2.0);
  struct Case {
    Vec3 p;
    int expected;  // 0: the first material, 1: the second
  };
  const Case cases[] = {
      {{0.5, 0.5, 0.5}, 0},       {{1.5, 0.5, 0.5}, 1},       {{1.5, 1.5, 0.5}, 0},
      {{1.5, 1.5, 1.5}, 1},       {{-0.5, 0.5, 0.5}, 1},      {{-0.5, -0.5, 0.5}, 0},
      {{-1e-300, 0.5, 0.5}, 1},   {{0.0, 0.5, 0.5}, 0},       {{-0.0, 0.5, 0.5}, 0},
      {{below, 0.5, 0.5}, 0},     {{1.0, 0.5, 0.5}, 1},       {{above, 0.5, 0.5}, 1},
      {{below, below, below}, 0}, {{above, above, above}, 1}, {{2.0, 2.0, 2.0}, 0},
      {{-3.0, 7.0, 0.25}, 0},     {{1e15 + 1, 0.5, 0.5}, 1}};
  for (const Case& c : cases) {
    SCOPED_TRACE(ToString(c.p));
    const MaterialMix mix = ResolveMaterial(ms, 2, c.p);
    ASSERT_EQ(mix.count, 1);
    EXPECT_EQ(mix.index[0], c.expected);
    EXPECT_EQ(mix.weight[0], 1.0);
    if (std::fabs(c.p.x()) < 1e9) {
      EXPECT_EQ(c.expected, Parity(c.p));
    }
  }
}

TEST(Checkerboard, UnderATransform) {
  // Cells 2 units wide, shifted by 0.5 along x and rotated 90 degrees about z: pattern space
  // from world space is p' = R^-1 (p - t) / 2, computed here by hand.
  const Transform placed = Transform::Translate(Vec3(0.5, 0, 0)) *
                           Transform::Rotate(Vec3(0, 0, 1), 90) * Transform::Scale(Vec3(2, 2, 2));
  const std::vector<Material> ms = {
      Plain("a", 1), Plain("b", 0),
      Pattern(Material::Pattern::kCheckerboard, 0, 1, placed.Inverse())};
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-6, 6);
  for (int i = 0; i < 2000; ++i) {
    const Vec3 p(u(rng), u(rng), u(rng));
    const Vec3 q = p - Vec3(0.5, 0, 0);
    const Vec3 local(q.y() / 2, -q.x() / 2, q.z() / 2);  // rotating by -90 degrees about z
    // Skip points within rounding of a cell wall, where the two computations may differ.
    const auto nearWall = [](double v) { return std::fabs(v - std::round(v)) < 1e-9; };
    if (nearWall(local.x()) || nearWall(local.y()) || nearWall(local.z())) continue;
    const MaterialMix mix = ResolveMaterial(ms, 2, p);
    ASSERT_EQ(mix.count, 1);
    EXPECT_EQ(mix.index[0], Parity(local)) << ToString(p);
  }
}

// ---- noise, marble, wood ------------------------------------------------------------------------

struct Sample {
  Vec3 world;
  double t;  // the expected weight of the second material
};

// Checks material 2 of ms against expected weights at many points, and that some of them mix.
void ExpectWeights(const std::vector<Material>& ms, const std::vector<Sample>& samples) {
  int mixed = 0, first = 0, second = 0;
  for (const Sample& s : samples) {
    SCOPED_TRACE(ToString(s.world));
    const MaterialMix mix = ResolveMaterial(ms, 2, s.world);
    ExpectValidMix(ms, mix);
    EXPECT_NEAR(WeightOf(mix, 1), s.t, 1e-12);
    EXPECT_NEAR(WeightOf(mix, 0), 1 - s.t, 1e-12);
    EXPECT_NEAR(PatternWeight(ms[2], s.world), s.t, 1e-12);
    mixed += s.t > 0 && s.t < 1;
    first += s.t == 0;
    second += s.t == 1;
  }
  // The formulas' ranges are exercised: blends and both clamped ends.
  EXPECT_GT(mixed, 50);
  EXPECT_GT(first, 5);
}

std::vector<Vec3> RandomPoints(int n, double extent, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-extent, extent);
  std::vector<Vec3> v;
  for (int i = 0; i < n; ++i) v.emplace_back(u(rng), u(rng), u(rng));
  return v;
}

TEST(NoisePattern, ClampedOctaveSum) {
  Material noise = Pattern(Material::Pattern::kNoise, 0, 1, Transform::Scale(Vec3(3, 3, 3)));
  noise.octaves = 4;
  const std::vector<Material> ms = {Plain("a", 1), Plain("b", 0), noise};
  std::vector<Sample> samples;
  for (const Vec3& p : RandomPoints(2000, 5, 4)) {
    const Vec3 q = 3 * p;
    samples.push_back({p, Clamp01(Reference::octaves(q.x(), q.y(), q.z(), 4))});
  }
  ExpectWeights(ms, samples);
}

TEST(MarblePattern, SineOfXPlusNoise) {
  Material marble = Pattern(Material::Pattern::kMarble, 0, 1);
  marble.octaves = 3;
  marble.frequency = 2.5;
  marble.amplitude = 4;
  const std::vector<Material> ms = {Plain("a", 1), Plain("b", 0), marble};
  std::vector<Sample> samples;
  for (const Vec3& p : RandomPoints(2000, 5, 5))
    samples.push_back(
        {p, Clamp01(std::sin(2.5 * p.x() + 4 * Reference::octaves(p.x(), p.y(), p.z(), 3)))});
  ExpectWeights(ms, samples);
  // Without noise (amplitude 0) the veins are planes x = const: sin(f x) exactly.
  Material plain = marble;
  plain.amplitude = 0;
  const std::vector<Material> ms0 = {Plain("a", 1), Plain("b", 0), plain};
  EXPECT_NEAR(PatternWeight(plain, Vec3(0.2, 7, -3)), std::sin(0.5), 1e-15);
  EXPECT_EQ(PatternWeight(plain, Vec3(-0.2, 7, -3)), 0.0);  // sin < 0 clamps to the first
  EXPECT_EQ(ResolveMaterial(ms0, 2, Vec3(-0.2, 7, -3)).count, 1);
}

TEST(WoodPattern, RingsAboutTheYAxis) {
  Material wood = Pattern(Material::Pattern::kWood, 0, 1, Transform::Translate(Vec3(-1, 0, 2)));
  wood.octaves = 2;
  wood.frequency = 6;
  wood.amplitude = 0.7;
  const std::vector<Material> ms = {Plain("a", 1), Plain("b", 0), wood};
  std::vector<Sample> samples;
  for (const Vec3& p : RandomPoints(2000, 4, 6)) {
    const Vec3 q = p + Vec3(-1, 0, 2);
    const double r = std::sqrt(q.x() * q.x() + q.z() * q.z());
    samples.push_back(
        {p, Clamp01(std::sin(6 * r + 0.7 * Reference::octaves(q.x(), q.y(), q.z(), 2)))});
  }
  ExpectWeights(ms, samples);
  // Without noise a ring is a cylinder about the pattern's y axis: the same along y.
  Material rings = wood;
  rings.amplitude = 0;
  for (double y : {-5.0, 0.0, 3.5})
    EXPECT_NEAR(PatternWeight(rings, Vec3(1.2, y, -2)), Clamp01(std::sin(6 * 0.2)), 1e-15);
}

// ---- nesting, invariants, checks ----------------------------------------------------------------

TEST(PatternMix, NestedPatternsResolveToPlainMaterials) {
  // A checkerboard of a noise (a, b) and a marble (c, d): each cell is the nested pattern's
  // mix at the same world point, read through that pattern's own transform.
  Material noise = Pattern(Material::Pattern::kNoise, 0, 1, Transform::Scale(Vec3(2, 2, 2)));
  noise.octaves = 3;
  Material marble = Pattern(Material::Pattern::kMarble, 2, 3);
  marble.frequency = 3;
  marble.amplitude = 2;
  marble.octaves = 2;
  const std::vector<Material> ms = {
      Plain("a", 0.1),
      Plain("b", 0.2),
      Plain("c", 0.3),
      Plain("d", 0.4),
      noise,
      marble,
      Pattern(Material::Pattern::kCheckerboard, 4, 5, Transform::Scale(Vec3(0.5, 0.5, 0.5)))};
  int even = 0, odd = 0;
  for (const Vec3& p : RandomPoints(3000, 6, 7)) {
    const MaterialMix mix = ResolveMaterial(ms, 6, p);
    ExpectValidMix(ms, mix);
    if (Parity(0.5 * p) == 0) {
      ++even;
      const Vec3 q = 2 * p;
      const double t = Clamp01(Reference::octaves(q.x(), q.y(), q.z(), 3));
      EXPECT_NEAR(WeightOf(mix, 0), 1 - t, 1e-12);
      EXPECT_NEAR(WeightOf(mix, 1), t, 1e-12);
      EXPECT_EQ(WeightOf(mix, 2) + WeightOf(mix, 3), 0.0);
    } else {
      ++odd;
      const double t =
          Clamp01(std::sin(3 * p.x() + 2 * Reference::octaves(p.x(), p.y(), p.z(), 2)));
      EXPECT_NEAR(WeightOf(mix, 2), 1 - t, 1e-12);
      EXPECT_NEAR(WeightOf(mix, 3), t, 1e-12);
      EXPECT_EQ(WeightOf(mix, 0) + WeightOf(mix, 1), 0.0);
    }
  }
  EXPECT_GT(even, 1000);
  EXPECT_GT(odd, 1000);
}

TEST(PatternMix, RepeatedMaterialsMergeAndWeightsStayValid) {
  // noise(a, checkerboard(a, b)): in the checkerboard's even cells both branches are a, which
  // comes back once with weight 1; nested noise of noises reaches 8 leaves.
  Material n1 = Pattern(Material::Pattern::kNoise, 0, 2);
  n1.octaves = 2;
  std::vector<Material> ms = {Plain("a", 1), Plain("b", 0),
                              Pattern(Material::Pattern::kCheckerboard, 0, 1), n1};
  EXPECT_EQ(MaxMixSize(ms, 3), 3);
  int merged = 0;
  for (const Vec3& p : RandomPoints(2000, 3, 8)) {
    const MaterialMix mix = ResolveMaterial(ms, 3, p);
    ExpectValidMix(ms, mix);
    if (Parity(p) == 0) {
      EXPECT_EQ(mix.count, 1);
      EXPECT_EQ(mix.index[0], 0);
      ++merged;
    }
  }
  EXPECT_GT(merged, 500);
  // Deeper: noise(n1, checker), noise(that, n1): leaves 3 + 2 = 5, then 5 + 3 = 8.
  Material n2 = Pattern(Material::Pattern::kNoise, 3, 2, Transform::Scale(Vec3(1.7, 1.7, 1.7)));
  ms.push_back(n2);
  Material n3 = Pattern(Material::Pattern::kNoise, 4, 3, Transform::Translate(Vec3(0.3, 0, 0)));
  ms.push_back(n3);
  EXPECT_EQ(MaxMixSize(ms, 4), 5);
  EXPECT_EQ(MaxMixSize(ms, 5), 8);
  for (const Vec3& p : RandomPoints(3000, 4, 9)) ExpectValidMix(ms, ResolveMaterial(ms, 5, p));
}

TEST(PatternMix, PlainMaterialIsItself) {
  const std::vector<Material> ms = {Plain("a", 1), Plain("b", 0)};
  const MaterialMix mix = ResolveMaterial(ms, 1, Vec3(3, 4, 5));
  ASSERT_EQ(mix.count, 1);
  EXPECT_EQ(mix.index[0], 1);
  EXPECT_EQ(mix.weight[0], 1.0);
  EXPECT_EQ(MaxMixSize(ms, 0), 1);
  EXPECT_EQ(PatternError(ms, Plain("c", 0.5)), "");
}

TEST(PatternMix, ReadersChecks) {
  std::vector<Material> ms = {Plain("a", 1), Plain("b", 0)};
  Material self = Pattern(Material::Pattern::kCheckerboard, 0, 2);  // index 2: itself
  EXPECT_NE(PatternError(ms, self).find("defined before it"), std::string::npos);
  EXPECT_NE(PatternError(ms, Pattern(Material::Pattern::kNoise, -1, 0)).find("defined before"),
            std::string::npos);
  Material octaves = Pattern(Material::Pattern::kNoise, 0, 1);
  octaves.octaves = -1;
  EXPECT_NE(PatternError(ms, octaves).find("\"octaves\""), std::string::npos);
  octaves.octaves = 0;  // no noise: the course's scenes use it
  EXPECT_EQ(PatternError(ms, octaves), "");
  octaves.octaves = kMaxPatternOctaves + 1;
  EXPECT_NE(PatternError(ms, octaves).find("\"octaves\""), std::string::npos);
  octaves.octaves = kMaxPatternOctaves;
  EXPECT_EQ(PatternError(ms, octaves), "");
  Material inf = Pattern(Material::Pattern::kMarble, 0, 1);
  inf.frequency = std::numeric_limits<double>::infinity();
  EXPECT_NE(PatternError(ms, inf).find("finite"), std::string::npos);
  // Doubling per level: 2, 4, 8, 16 plain materials are allowed; 32 is not.
  for (int level = 0; level < 4; ++level) {
    const int last = static_cast<int>(ms.size()) - 1;
    const Material m = level == 0 ? Pattern(Material::Pattern::kNoise, 0, 1)
                                  : Pattern(Material::Pattern::kNoise, last, last);
    ASSERT_EQ(PatternError(ms, m), "") << level;
    ms.push_back(m);
    EXPECT_EQ(MaxMixSize(ms, static_cast<int>(ms.size()) - 1), 2 << level);
  }
  const int last = static_cast<int>(ms.size()) - 1;
  const Material tooMany = Pattern(Material::Pattern::kNoise, last, last);
  EXPECT_NE(PatternError(ms, tooMany).find("more than 16"), std::string::npos);
  ms.push_back(tooMany);  // unchecked: MaxMixSize saturates
  EXPECT_EQ(MaxMixSize(ms, static_cast<int>(ms.size()) - 1), kMaxMaterialMix + 1);
}

// ---- JSON ---------------------------------------------------------------------------------------

std::string SceneText(const std::string& materials, const std::string& material = "\"p\"") {
  return "{\"materials\": {" + materials + "},\n\"scene\": {\"sphere\": {\"radius\": 1}, " +
         "\"material\": " + material + "}}";
}

std::optional<InputError> ErrorOf(const std::string& text) {
  try {
    ReadJsonScene(text, "m.json", {});
  } catch (const InputError& e) {
    return e;
  }
  return std::nullopt;
}

// The error's line and column are those of the first `at` in the text; its message has `part`.
void ExpectErrorAt(const std::string& text, const std::string& at, const std::string& part) {
  SCOPED_TRACE(text);
  const auto e = ErrorOf(text);
  ASSERT_TRUE(e.has_value()) << "no error";
  const auto [line, column] = testing::LineColumnOf(text, at);
  ASSERT_GT(line, 0) << "test bug: " << at;
  EXPECT_EQ(e->line(), line) << e->what();
  EXPECT_EQ(e->column(), column) << e->what();
  EXPECT_NE(e->message().find(part), std::string::npos) << e->what();
}

TEST(JsonMaterials, RecursiveRayKeys) {
  const Scene s = ReadJsonScene(SceneText("\"p\": {\"diffuse\": 0.2, \"reflective\": 0.5,\n"
                                          "\"transparent\": [0.9, 1, 0.8], \"ior\": 1.5, "
                                          "\"fresnel\": true}"),
                                "m.json", {});
  ASSERT_EQ(s.materials.size(), 1u);
  const Material& m = s.materials[0];
  EXPECT_EQ(m.reflective, Vec3::Constant(0.5));
  EXPECT_EQ(m.transparent, Vec3(0.9, 1, 0.8));
  EXPECT_EQ(m.indexOfRefraction, 1.5);
  EXPECT_TRUE(m.fresnel);
  EXPECT_FALSE(m.IsPattern());
  // Defaults: nothing reflected or transmitted, vacuum's index, no Fresnel.
  const Scene d = ReadJsonScene(SceneText("\"p\": {}"), "m.json", {});
  EXPECT_EQ(d.materials[0].reflective, Vec3::Zero());
  EXPECT_EQ(d.materials[0].transparent, Vec3::Zero());
  EXPECT_EQ(d.materials[0].indexOfRefraction, 1.0);
  EXPECT_FALSE(d.materials[0].fresnel);
}

TEST(JsonMaterials, PatternsByNameAndInline) {
  const Scene s = ReadJsonScene(
      SceneText(
          "\"white\": {\"diffuse\": 1}, \"black\": {\"diffuse\": 0.05},\n"
          "\"p\": {\"pattern\": \"checkerboard\", \"materials\": [\"white\", \"black\"],\n"
          "      \"transform\": [{\"scale\": 2}, {\"translate\": [1, 0, 0]}]},\n"
          "\"m\": {\"pattern\": \"marble\", \"materials\": [\"p\", {\"diffuse\": [1, 0, 0]}],\n"
          "      \"octaves\": 5, \"frequency\": 3, \"amplitude\": 0.5}",
          "\"m\""),
      "m.json", {});
  ASSERT_EQ(s.materials.size(), 5u);  // white, black, p, the inline red, m
  const Material& p = s.materials[2];
  EXPECT_EQ(p.pattern, Material::Pattern::kCheckerboard);
  EXPECT_EQ(p.first, 0);
  EXPECT_EQ(p.second, 1);
  // The transform places the pattern like a node's: cells 2 wide, starting at x = 1.
  const Vec3 local = p.patternFromWorld.Point(Vec3(5, 2, -4));
  EXPECT_NEAR(local.x(), 2, 1e-15);
  EXPECT_NEAR(local.y(), 1, 1e-15);
  EXPECT_NEAR(local.z(), -2, 1e-15);
  EXPECT_EQ(ResolveMaterial(s.materials, 2, Vec3(1.5, 0.5, 0.5)).index[0], 0);  // cell 0
  EXPECT_EQ(ResolveMaterial(s.materials, 2, Vec3(0.5, 0.5, 0.5)).index[0], 1);  // cell -1
  EXPECT_EQ(ResolveMaterial(s.materials, 2, Vec3(3.5, 0.5, 0.5)).index[0], 1);  // cell 1
  const Material& m = s.materials[4];
  EXPECT_EQ(m.pattern, Material::Pattern::kMarble);
  EXPECT_EQ(m.first, 2);
  EXPECT_EQ(m.second, 3);
  EXPECT_EQ(s.materials[3].diffuse, Vec3(1, 0, 0));
  EXPECT_EQ(m.octaves, 5);
  EXPECT_EQ(m.frequency, 3);
  EXPECT_EQ(m.amplitude, 0.5);
  EXPECT_EQ(MaxMixSize(s.materials, 4), 3);
  // The node's material is the marble; defaults of a pattern left unsaid are 1.
  const Scene n = ReadJsonScene(SceneText("\"a\": {}, \"b\": {}, \"p\": {\"pattern\": \"noise\", "
                                          "\"materials\": [\"a\", \"b\"]}"),
                                "m.json", {});
  EXPECT_EQ(n.materials[2].octaves, 1);
  EXPECT_TRUE(n.materials[2].patternFromWorld.IsIdentity());
}

TEST(JsonMaterials, LocatedErrors) {
  const std::string ab = "\"a\": {}, \"b\": {},\n";
  ExpectErrorAt(SceneText("\"p\": {\"ior\": -1.5}"), "-1.5", "\"ior\" must be positive");
  ExpectErrorAt(SceneText("\"p\": {\"ior\": 0}"), "0}", "\"ior\" must be positive");
  ExpectErrorAt(SceneText("\"p\": {\"fresnel\": 1}"), "1}", "\"fresnel\" must be true or false");
  ExpectErrorAt(SceneText("\"p\": {\"reflective\": -0.5}"), "-0.5", "must not be negative");
  ExpectErrorAt(SceneText("\"p\": {\"transparent\": [1, 1]}"), "[1, 1]", "must be a color");
  ExpectErrorAt(SceneText(ab + "\"p\": {\"pattern\": \"checker\", \"materials\": [\"a\", \"b\"]}"),
                "\"checker\"", "unknown pattern \"checker\"; did you mean \"checkerboard\"?");
  ExpectErrorAt(SceneText(ab + "\"p\": {\"pattern\": \"stripes\", \"materials\": [\"a\", \"b\"]}"),
                "\"stripes\"", "expected one of: checkerboard, noise, marble, wood");
  ExpectErrorAt(SceneText(ab + "\"p\": {\"pattern\": 3}"), "3}", "\"pattern\" must be a string");
  ExpectErrorAt(SceneText(ab + "\"p\": {\"pattern\": \"noise\", \"materials\": [\"a\", \"p\"]}"),
                "\"p\"]", "a pattern cannot mix itself");
  ExpectErrorAt(SceneText(ab + "\"p\": {\"pattern\": \"wood\", \"materials\": [\"c\", \"a\"]},\n"
                               "\"c\": {}"),
                "\"c\", ", "\"c\" is defined after the pattern \"p\"");
  ExpectErrorAt(SceneText(ab + "\"p\": {\"pattern\": \"wood\", \"materials\": [\"a\", \"zz\"]}"),
                "\"zz\"", "unknown material \"zz\"");
  ExpectErrorAt(SceneText(ab + "\"p\": {\"pattern\": \"wood\", \"materials\": [\"a\"]}"), "[\"a\"]",
                "an array of 2 materials");
  ExpectErrorAt(SceneText(ab + "\"p\": {\"pattern\": \"wood\"}"), "{\"pattern\": \"wood\"}",
                "missing the required key \"materials\"");
  // Fields that do not belong: a plain key on a pattern, another pattern's key, a pattern key
  // on a plain material, an unknown key.
  ExpectErrorAt(
      SceneText(ab + "\"p\": {\"pattern\": \"checkerboard\", \"materials\": [\"a\", \"b\"], "
                     "\"diffuse\": 1}"),
      "\"diffuse\"", "\"diffuse\" does not belong to a checkerboard pattern");
  ExpectErrorAt(
      SceneText(ab + "\"p\": {\"pattern\": \"checkerboard\", \"materials\": [\"a\", \"b\"], "
                     "\"octaves\": 2}"),
      "\"octaves\"", "\"octaves\" does not belong to a checkerboard pattern");
  ExpectErrorAt(SceneText(ab + "\"p\": {\"pattern\": \"noise\", \"materials\": [\"a\", \"b\"], "
                               "\"frequency\": 2}"),
                "\"frequency\"", "does not belong to a noise pattern");
  ExpectErrorAt(SceneText("\"p\": {\"diffuse\": 1, \"octaves\": 3}"), "\"octaves\"",
                "\"octaves\" belongs to a pattern material");
  ExpectErrorAt(SceneText(ab + "\"p\": {\"pattern\": \"marble\", \"materials\": [\"a\", \"b\"], "
                               "\"amplitud\": 2}"),
                "\"amplitud\"", "did you mean \"amplitude\"?");
  ExpectErrorAt(SceneText(ab + "\"p\": {\"pattern\": \"marble\", \"materials\": [\"a\", \"b\"], "
                               "\"octaves\": 2.5}"),
                "2.5", "\"octaves\" must be a whole number from 1 to 40");
  ExpectErrorAt(SceneText(ab + "\"p\": {\"pattern\": \"marble\", \"materials\": [\"a\", \"b\"], "
                               "\"octaves\": 41}"),
                "41", "\"octaves\" must be a whole number from 1 to 40");
  ExpectErrorAt(SceneText(ab + "\"p\": {\"pattern\": \"noise\", \"materials\": [\"a\", \"b\"], "
                               "\"transform\": {\"scale\": 0}}"),
                "0}}", "zero factor");
  // Too many mixed materials: each level doubles, 2 4 8 16 and then 32.
  std::string chain = ab + "\"n1\": {\"pattern\": \"noise\", \"materials\": [\"a\", \"b\"]}";
  for (int i = 2; i <= 5; ++i)
    chain += ",\n\"n" + std::to_string(i) + "\": {\"pattern\": \"noise\", \"materials\": [\"n" +
             std::to_string(i - 1) + "\", \"n" + std::to_string(i - 1) + "\"]}";
  ExpectErrorAt(SceneText(chain, "\"n5\""), "[\"n4\"", "mixes more than 16 plain materials");
  EXPECT_FALSE(ErrorOf(SceneText(chain.substr(0, chain.rfind(",\n")), "\"n4\"")).has_value());
}

TEST(JsonMaterials, RecursiveRayKeysAndPatternsRenderWithoutWarning) {
  const Scene s =
      ReadJsonScene(SceneText("\"a\": {\"reflective\": 1}, \"b\": {\"ior\": 1.3},\n"
                              "\"p\": {\"pattern\": \"noise\", \"materials\": [\"a\", \"b\"]}"),
                    "m.json", {});
  EXPECT_TRUE(s.warnings.empty());
  EXPECT_EQ(s.materials[0].reflective, Vec3::Ones());
  EXPECT_EQ(s.materials[1].indexOfRefraction, 1.3);
}

class CsgrtRenderMaterials : public testing::ScratchFiles {
 protected:
  CsgrtRenderMaterials() : ScratchFiles("csgrt_material_test") {}
};

TEST_F(CsgrtRenderMaterials, BadMaterialExitsTwoWithItsLocation) {
  const std::string scene =
      Write("bad.json",
            "{\"materials\": {\"a\": {}, \"b\": {},\n"
            "  \"p\": {\"pattern\": \"wood\", \"materials\": [\"a\", \"b\"], "
            "\"ior\": 1.5}},\n"
            " \"scene\": {\"sphere\": {\"radius\": 1}, \"material\": \"p\"}}");
  const std::string err = (dir_ / "err.txt").string(), out = (dir_ / "out.png").string();
  const std::string cmd = "'" + std::string(CSGRT_BINARY_DIR) + "/csgrt' render '" + scene +
                          "' -o '" + out + "' --imgsize 8,8 2> '" + err + "'";
  const int raw = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(raw));
  EXPECT_EQ(WEXITSTATUS(raw), 2);
  std::ifstream f(err);
  const std::string text((std::istreambuf_iterator<char>(f)), {});
  EXPECT_NE(text.find("bad.json:2:53: \"ior\" does not belong to a wood pattern"),
            std::string::npos)
      << text;
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace csgrt
