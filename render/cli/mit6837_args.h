// The MIT 6.837 course's command line, accepted as an alias of csgrt render:
//
//   csgrt -input scene.txt -size 200 200 -output out.tga [-depth 9 11 depth.tga]
//         [-normals normals.tga] [-shade_back] [-shadows] [-stats]
//
// Each of -output, -depth and -normals names an image; each becomes one `csgrt render` run
// (colour; distance with the ramp NEAR..FAR, near white; normals as |n|). As in the course,
// shadows are cast only with -shadows. Flags for features csgrt does not have (-bounces,
// -weight, -gui, -tessellation, -gouraud) are accepted and ignored.
#pragma once

#include <string>
#include <vector>

namespace csgrt {

// True when the arguments (after the program name) start with one of the course's flags.
bool IsMitCommandLine(const std::vector<std::string>& args);

// The `csgrt render ...` argument lists (without the program name) the course's flags stand
// for, in the order -output, -depth, -normals. Throws std::invalid_argument with a usage
// message for unknown flags, missing values or no -input / no image.
std::vector<std::vector<std::string>> TranslateMitCommandLine(const std::vector<std::string>& args);

}  // namespace csgrt
