#include "render/distributed/mpi_session.h"

#include <dlfcn.h>

#include <cstdlib>
#include <stdexcept>

#include "render/distributed/mpi_abi.h"
#include "render/modules/module_loader.h"

namespace csgrt {

namespace {

constexpr const char* kModuleFile = "libcsgrt_mpi.so";
#ifdef CSGRT_WITH_MPI
constexpr const char* kModuleBuildPath = CSGRT_MPI_MODULE_BUILD_PATH;
#else
constexpr const char* kModuleBuildPath = nullptr;  // no module: only CSGRT_MPI_MODULE names one
#endif

bool EnvInt(const char* name, int* value) {
  const char* s = std::getenv(name);
  if (!s || !*s) return false;
  char* end = nullptr;
  const long v = std::strtol(s, &end, 10);
  if (*end != '\0' || v < 0 || v > (1 << 30)) return false;
  *value = static_cast<int>(v);
  return true;
}

}  // namespace

MpiLaunch DetectMpiLaunch() {
  // Each launcher's rank and size variables; PMIx gives no size variable of its own but the
  // universe size.
  struct Vars {
    const char *rank, *size;
  };
  static const Vars kLaunchers[] = {
      {"OMPI_COMM_WORLD_RANK", "OMPI_COMM_WORLD_SIZE"},
      {"PMI_RANK", "PMI_SIZE"},
      {"PMIX_RANK", "PMIX_UNIV_SIZE"},
      {"MV2_COMM_WORLD_RANK", "MV2_COMM_WORLD_SIZE"},
  };
  MpiLaunch l;
  for (const Vars& v : kLaunchers) {
    int rank = 0, size = 0;
    if (!EnvInt(v.rank, &rank)) continue;
    l.detected = true;
    l.rank = rank;
    l.size = EnvInt(v.size, &size) && size > 0 ? size : 0;  // 0: unknown until MPI_Init
    l.launcher = v.rank;
    return l;
  }
  return l;
}

bool BuiltWithMpi() {
#ifdef CSGRT_WITH_MPI
  return true;
#else
  return false;
#endif
}

std::vector<std::string> MpiModuleCandidates() {
  return ModuleCandidates("CSGRT_MPI_MODULE", kModuleFile, kModuleBuildPath);
}

MpiSession& MpiSession::Get() {
  static MpiSession session;
  return session;
}

bool MpiSession::Join(std::string* error) {
  if (api_) return true;
  const CsgrtMpiApi* api = nullptr;
  const auto bind = [&api](void* handle) {
    auto fn = reinterpret_cast<CsgrtMpiApiFn>(::dlsym(handle, "csgrt_mpi_api"));
    api = fn ? fn() : nullptr;
    return api && api->abi == CSGRT_MPI_MODULE_ABI;
  };
  std::string tried;
  // Global: Open MPI loads its own components with dlopen, and they look for libmpi's symbols
  // in the global scope.
  if (!LoadModule(MpiModuleCandidates(), RTLD_NOW | RTLD_GLOBAL, bind, &tried)) {
    *error = std::string("cannot load csgrt's MPI module ") + kModuleFile + "; looked for:" +
             (tried.empty() ? std::string("\n  (none: this build has no MPI)") : tried);
    return false;
  }
  char err[256] = "";
  int rank = 0, size = 1;
  if (api->join(&rank, &size, err, sizeof err) != 0) {
    *error = std::string("cannot join the MPI job: ") + err;
    return false;
  }
  api_ = api;
  rank_ = rank;
  size_ = size;
  return true;  // the module stays loaded until the process ends
}

MpiSession::~MpiSession() {
  if (api_) api_->finalize();
}

void MpiSession::Check(int rc, const char* what) const {
  if (rc != 0)
    throw std::runtime_error("MPI " + std::string(what) + " failed (error " + std::to_string(rc) +
                             ") on rank " + std::to_string(rank_));
}

void MpiSession::Send(const void* data, size_t bytes, int dest, int tag) const {
  Check(api_->send(data, static_cast<long long>(bytes), dest, tag), "send");
}

void MpiSession::Recv(void* data, size_t bytes, int source, int tag) const {
  Check(api_->recv(data, static_cast<long long>(bytes), source, tag), "receive");
}

bool MpiSession::Probe(int source, int tag, MpiMessage* m) const {
  int found = 0, src = -1, tg = -1;
  long long bytes = 0;
  Check(api_->probe(source, tag, &found, &src, &tg, &bytes), "probe");
  if (!found) return false;
  m->source = src;
  m->tag = tg;
  m->bytes = static_cast<size_t>(bytes);
  return true;
}

void MpiSession::Broadcast(void* data, size_t bytes) const {
  Check(api_->broadcast(data, static_cast<long long>(bytes), 0), "broadcast");
}

std::vector<int> MpiSession::Agree(std::vector<int> values) const {
  uint64_t n = Agree<uint64_t>(values.size());
  values.resize(n);
  if (n) Broadcast(values.data(), n * sizeof(int));
  return values;
}

void MpiSession::AbortJob(int status) const {
  if (api_) api_->abort_job(status);
  std::_Exit(status);
}

}  // namespace csgrt
