#include "render/cli/mit6837_args.h"

#include <stdexcept>

namespace csgrt {

namespace {

const char* const kKnownFlags[] = {
    "-input", "-size",    "-output", "-depth", "-normals",      "-shade_back", "-shadows",
    "-stats", "-bounces", "-weight", "-gui",   "-tessellation", "-gouraud"};

}  // namespace

bool IsMitCommandLine(const std::vector<std::string>& args) {
  if (args.empty()) return false;
  for (const char* f : kKnownFlags)
    if (args[0] == f) return true;
  return false;
}

std::vector<std::vector<std::string>> TranslateMitCommandLine(
    const std::vector<std::string>& args) {
  std::string input, output, depthOut, normalsOut, width, height, near, far;
  bool shadeBack = false, shadows = false, stats = false;
  size_t i = 0;
  auto value = [&](const std::string& flag) -> std::string {
    if (i + 1 >= args.size()) throw std::invalid_argument(flag + " needs a value");
    return args[++i];
  };
  for (; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "-input") {
      input = value(a);
    } else if (a == "-size") {
      width = value(a);
      height = value(a);
    } else if (a == "-output") {
      output = value(a);
    } else if (a == "-depth") {
      near = value(a);
      far = value(a);
      depthOut = value(a);
    } else if (a == "-normals") {
      normalsOut = value(a);
    } else if (a == "-shade_back") {
      shadeBack = true;
    } else if (a == "-shadows") {
      shadows = true;
    } else if (a == "-stats") {
      stats = true;
    } else if (a == "-bounces" || a == "-weight") {
      value(a);  // reflections and refraction: not rendered
    } else if (a == "-tessellation") {
      value(a);
      value(a);  // the OpenGL preview's
    } else if (a == "-gui" || a == "-gouraud") {
      // the OpenGL preview's
    } else {
      throw std::invalid_argument("unknown MIT 6.837 flag \"" + a +
                                  "\" (csgrt accepts -input F -size W H -output F -depth NEAR "
                                  "FAR F -normals F -shade_back -shadows -stats)");
    }
  }
  if (input.empty()) throw std::invalid_argument("-input SCENE is missing");
  if (output.empty() && depthOut.empty() && normalsOut.empty())
    throw std::invalid_argument("no image to write: give -output, -depth or -normals");
  std::vector<std::string> common = {"render", input, "--format=mit6837"};
  if (!width.empty()) common.push_back("--imgsize=" + width + "," + height);
  if (shadeBack) common.push_back("--shade-back");
  if (!shadows) common.push_back("--no-shadows");
  if (stats) common.push_back("--stats");
  std::vector<std::vector<std::string>> runs;
  auto add = [&](const std::string& out, std::vector<std::string> extra) {
    if (out.empty()) return;
    std::vector<std::string> run = common;
    run.push_back("--output=" + out);
    run.insert(run.end(), extra.begin(), extra.end());
    runs.push_back(std::move(run));
  };
  add(output, {"--mode=color"});
  add(depthOut, {"--mode=distance", "--depth-range=" + near + "," + far});
  add(normalsOut, {"--mode=normal"});
  return runs;
}

}  // namespace csgrt
