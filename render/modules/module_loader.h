// Finding and loading one of csgrt's run-time modules (libcsgrt_oiio.so, libcsgrt_mpi.so): the
// places a module is looked for, and the dlopen of each in turn until one is csgrt's own version.
// Each module's caller keeps its own symbols, dlopen flags and error message.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace csgrt {

// Where a module is looked for: the file $envVariable names, alone, when it is set; else, in
// order, the installed module folder relative to the running program (<bin>/../<libdir>/csgrt),
// beside the program itself, and buildPath (the module as this build made it). A null buildPath
// (the build has no such module) leaves only the variable.
std::vector<std::string> ModuleCandidates(const char* envVariable, const char* moduleFile,
                                          const char* buildPath);

// Looks up a loaded module's symbols and checks that it is built for this csgrt; false if not.
using ModuleBinder = std::function<bool(void* handle)>;

// dlopens each candidate with dlopenFlags and hands it to bind; returns the first handle bind
// accepts (it stays loaded until the process ends), or null. A candidate that is missing, that
// dlopen refuses, or that bind rejects (it is closed again) adds a line "\n  path (why)" to
// *tried.
void* LoadModule(const std::vector<std::string>& candidates, int dlopenFlags,
                 const ModuleBinder& bind, std::string* tried);

}  // namespace csgrt
