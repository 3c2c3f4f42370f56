// csgrt render SCENE -o OUT: load, compile, render, write (temporary file, then rename).
#include <sys/resource.h>
#include <unistd.h>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <exception>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "render/camera.h"
#include "render/cli/cli.h"
#include "render/cli/frames.h"
#include "render/cli/progress.h"
#include "render/cli/scene_options.h"
#include "render/distributed/distributed_render.h"
#include "render/distributed/mpi_session.h"
#include "render/image/image_io.h"
#include "render/image/image_module.h"
#include "render/image/image_writer_process.h"
#include "render/mit_grid/grid_view.h"
#include "render/readers/openscad_camera.h"
#include "render/readers/scene_load.h"
#include "render/renderer.h"
#include "render/shading.h"

namespace csgrt::cli {

namespace {

// Every option of the command in one place, so more (--camera, --projection, --viewall,
// --autocenter, ...) can be registered beside these and applied in ApplyToScene/ApplyToSettings.
struct RenderCommandOptions {
  std::string scene;
  std::string output;
  std::vector<int> imgsize;  // W,H; empty: the scene's image size
  std::string mode = "color";
  std::vector<double> depthRange;  // NEAR,FAR; empty: from the scene's bounds
  int samples = 0;                 // 0: the scene's
  int threads = 0;                 // 0: the machine's cores
  bool noShadows = false;
  SceneOptions sceneOptions;  // --format, --facets, --limit, --werror
  // OpenSCAD's camera conventions (render/readers/openscad_camera.h).
  std::string camera;      // --camera: 6 numbers (eye, centre) or 7 (gimbal)
  std::string projection;  // --projection: o or p
  bool viewall = false, autocenter = false;
  bool shadeBack = false;  // MIT 6.837 scenes: shade back faces (-shade_back)
  bool stats = false;
  // Recursive rays: --bounces N (deepest reflection/refraction), --weight W (smallest
  // contribution traced); unset: the scene format's default.
  int bounces = -1;
  double weight = -1;
  bool bouncesGiven = false, weightGiven = false;
  // Animations (render/cli/frames.h): frames at $t = i / frames; 0 renders one image.
  int frames = 0;
  std::string frameRange;  // FIRST:LAST, inclusive
  bool resume = false;     // skip frames already written
  // The MIT 6.837 course's grid (render/mit_grid/): --grid is an acceleration hint (the BVH
  // renders, the image is the same; --stats reports the grid); --visualize-grid renders the
  // course's view of its cells instead of the scene.
  std::string grid, visualizeGrid;
  // Sampling and reconstruction (render/sampling.h); empty: the scene's.
  std::string sampler, filter;
  // The course's pictures of the samples and of the filter: FILE ZOOM each (empty: none).
  std::vector<std::string> renderSamples, renderFilter;
};

// The sampling options checked and resolved, before anything is loaded.
struct SamplingRequest {
  bool samplerGiven = false, filterGiven = false;
  SamplerKind sampler = SamplerKind::kStratified;
  FilterSpec filter;
  int samplesZoom = 0, filterZoom = 0;  // 0: no such picture
};

// False (after a message) for a bad --sampler, --filter or picture request.
bool ParseSampling(const RenderCommandOptions& o, RenderMode mode, SamplingRequest* r) {
  if (!o.sampler.empty()) {
    if (!ParseSamplerKind(o.sampler, &r->sampler)) {
      std::fprintf(stderr,
                   "csgrt render: --sampler: expected stratified, random, uniform or jittered, "
                   "got \"%s\"\n",
                   o.sampler.c_str());
      return false;
    }
    r->samplerGiven = true;
  }
  if (!o.filter.empty()) {
    std::string why;
    if (!ParseFilterSpec(o.filter, &r->filter, &why)) {
      std::fprintf(stderr, "csgrt render: --filter: %s\n", why.c_str());
      return false;
    }
    r->filterGiven = true;
  }
  if ((r->samplerGiven || (r->filterGiven && r->filter.kind != FilterKind::kNone)) &&
      mode == RenderMode::kId) {
    std::fprintf(stderr,
                 "csgrt render: --sampler and --filter do not apply to --mode id (one sample "
                 "through each pixel's centre: averaging ids would invent colours)\n");
    return false;
  }
  auto zoom = [](const std::vector<std::string>& v, const char* flag, int* z) {
    if (v.empty()) return true;
    char* end = nullptr;
    const long n = std::strtol(v[1].c_str(), &end, 10);
    if (v[1].empty() || *end != '\0' || n < 1 || n > 1024) {
      std::fprintf(stderr,
                   "csgrt render: %s FILE ZOOM: ZOOM must be a whole number 1 .. 1024, got "
                   "\"%s\"\n",
                   flag, v[1].c_str());
      return false;
    }
    *z = static_cast<int>(n);
    return true;
  };
  return zoom(o.renderSamples, "--render-samples", &r->samplesZoom) &&
         zoom(o.renderFilter, "--render-filter", &r->filterZoom);
}

// SIGINT/SIGTERM: the first one asks the render to stop (the command then removes its temporary
// file and exits 128 + signal); a second one removes it from the handler and exits at once.
std::atomic<bool> g_cancel{false};
volatile std::sig_atomic_t g_signal = 0;

extern "C" void OnSignal(int sig) {
  if (g_cancel.load()) {
    if (const char* tmp = LiveTempPath()) ::unlink(tmp);
    ::_exit(128 + sig);
  }
  g_signal = sig;
  g_cancel.store(true);
}

class SignalGuard {
 public:
  SignalGuard() {
    g_cancel = false;
    g_signal = 0;
    oldInt_ = std::signal(SIGINT, OnSignal);
    oldTerm_ = std::signal(SIGTERM, OnSignal);
  }
  ~SignalGuard() {
    std::signal(SIGINT, oldInt_);
    std::signal(SIGTERM, oldTerm_);
  }
  bool Interrupted() const { return g_cancel.load(); }
  int ExitCode() const { return 128 + (g_signal ? g_signal : SIGINT); }

 private:
  void (*oldInt_)(int);
  void (*oldTerm_)(int);
};

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// The processes a render runs in: this one alone (mpi null), or the ranks of an MPI job, where
// rank 0 is the only one that prints, checks and writes files.
struct Job {
  const MpiSession* mpi = nullptr;
  bool Root() const { return !mpi || mpi->IsRoot(); }
};

// A rank that stops because rank 0 failed (rank 0 says why): its exit status, nothing printed.
struct QuietExit {
  int status;
};

// Runs step on rank 0 alone, then tells every rank whether it succeeded: rank 0 rethrows its
// error (the command prints it), the others stop quietly. Alone, step just runs.
template <typename Step>
void OnRootFirst(const Job& job, Step&& step) {
  if (!job.mpi) {
    step();
    return;
  }
  std::exception_ptr failed;
  if (job.Root()) try {
      step();
    } catch (...) {
      failed = std::current_exception();
    }
  const int ok = job.mpi->Agree<int>(failed ? 0 : 1);
  if (failed) std::rethrow_exception(failed);
  if (!ok) throw QuietExit{2};
}

// Rank 0's exit status for every rank (a loop over frames goes on only if it does).
int AgreeStatus(const Job& job, int status) {
  return job.mpi ? job.mpi->Agree<int>(status) : status;
}

// How one image's work is shared out in a job.
enum class Share {
  kAlone,      // this process renders it (no job, or a whole frame on rank 0)
  kTiles,      // every rank renders tiles of it; rank 0 writes it
  kWholeFrame  // this rank renders all of it; rank 0 writes it (sent by SendImage)
};

// What RenderImage tells an animation's loop about the frame it rendered.
struct FrameInfo {
  int frame = 0;
  int width = 0, height = 0, channels = 0;
  PixelEncoding encoding = PixelEncoding::kSrgb;
};

// Whether OUT (an output path or frame pattern) names a float format (raw distances).
bool IsFloatOutput(const std::string& path) {
  ImageFormat f;
  return ImageFormatFromPath(path, &f) && IsFloatFormat(f);
}

void ApplyToSettings(const RenderCommandOptions& o, const Scene& scene, RenderMode mode,
                     bool floatOutput, RenderSettings* s) {
  s->width = o.imgsize.empty() ? scene.width : o.imgsize[0];
  s->height = o.imgsize.empty() ? scene.height : o.imgsize[1];
  s->mode = mode;
  s->samples = o.samples > 0 ? o.samples : scene.samples;
  s->shadows = !o.noShadows;
  s->rawDistance = mode == RenderMode::kDistance && floatOutput;
  if (!o.depthRange.empty()) {
    s->depthRangeGiven = true;
    s->depthNear = o.depthRange[0];
    s->depthFar = o.depthRange[1];
  }
  s->threads = o.threads;
  s->sampler = scene.sampler;
  s->filter = scene.filter;
  s->bounces = o.bouncesGiven ? o.bounces : -1;
  s->weight = o.weightGiven ? o.weight : -1;
}

// CPU time of this process's threads so far (user and system): the render phase's CPU, which
// other processes (the image writer loading OpenImageIO) do not inflate.
double ProcessCpuSeconds() {
  rusage u{};
  ::getrusage(RUSAGE_SELF, &u);
  auto seconds = [](const timeval& t) { return t.tv_sec + t.tv_usec * 1e-6; };
  return seconds(u.ru_utime) + seconds(u.ru_stime);
}

void PrintStats(const Scene& scene, const CsgTree& tree, const RenderSettings& settings,
                const RenderStats& rs, const double phase[6], long writerPeakKb) {
  const CompileStats& c = tree.Stats();
  const double total = phase[0] + phase[1] + phase[2] + phase[3];
  const uint64_t rays = rs.primaryRays + rs.shadowRays;
  std::fprintf(stderr,
               "image        %d x %d, %s, %d sample(s) per pixel, %d thread(s) on %d process(es), "
               "%llu tiles\n",
               settings.width, settings.height, ToString(settings.mode), rs.samplesPerPixel,
               rs.threads, rs.ranks, static_cast<unsigned long long>(rs.tiles));
  std::fprintf(stderr,
               "sampling     %s sampler, filter %s; %llu samples traced again for tile margins, "
               "%llu pixels with no weighted sample\n",
               ToString(settings.sampler), ToString(settings.filter).c_str(),
               static_cast<unsigned long long>(rs.marginSamples),
               static_cast<unsigned long long>(rs.unweightedPixels));
  std::fprintf(stderr,
               "scene        %zu input nodes -> %zu leaves, %zu operators (%zu nearest-surface "
               "groups), depth %zu\n",
               c.inputNodes, c.leaves, c.operators, c.groups, tree.Depth());
  std::fprintf(stderr,
               "left out     %zu flattened into their parents, %zu subtrahends missing their "
               "minuend, %zu empty intersections folded; %zu BVHs, %zu surfaces\n",
               c.flattened, c.droppedSubtrahends, c.foldedEmpty, c.bvhNodes, c.surfaces);
  std::fprintf(stderr, "per render   %s\n",
               settings.mode == RenderMode::kDistance
                   ? "distance view: no normals, no shading, no shadow rays"
               : settings.mode != RenderMode::kColor ? "no shading, no shadow rays"
               : scene.lights.empty()                ? "no lights: no shadow rays"
               : !settings.shadows                   ? "shadows off: no shadow rays"
                                                     : "shading with shadows");
  std::fprintf(stderr, "rays         %llu primary, %llu shadow, %llu reflected/refracted\n",
               static_cast<unsigned long long>(rs.primaryRays),
               static_cast<unsigned long long>(rs.shadowRays),
               static_cast<unsigned long long>(rs.secondaryRays));
  const double perRay = rays ? 1.0 / rays : 0;
  std::fprintf(stderr,
               "work         %llu nodes visited (%.2f per ray), %llu culled by bounds, %llu "
               "primitive tests (%.2f per ray), %llu span merges\n",
               static_cast<unsigned long long>(rs.eval.nodesVisited), rs.eval.nodesVisited * perRay,
               static_cast<unsigned long long>(rs.eval.boundsCulled),
               static_cast<unsigned long long>(rs.eval.primitiveTests),
               rs.eval.primitiveTests * perRay, static_cast<unsigned long long>(rs.eval.merges));
  std::fprintf(stderr,
               "shortcuts    %llu rays by first boundary only, %llu shadow rays by the any-hit "
               "rule, %llu evaluation windows widened; %.2f span merges per ray\n",
               static_cast<unsigned long long>(rs.eval.firstHitRays),
               static_cast<unsigned long long>(rs.eval.occludedRays),
               static_cast<unsigned long long>(rs.eval.windowRetries), rs.eval.merges * perRay);
  if (settings.mode == RenderMode::kDistance && !settings.rawDistance)
    std::fprintf(stderr, "depth range  %.17g,%.17g\n", rs.depthNear, rs.depthFar);
  std::fprintf(stderr,
               "time         load %.3f s, compile %.3f s, render %.3f s (%.2f Mrays/s; %.3f s of "
               "CPU), write %.3f s (%.3f s of it waiting for the image module), total %.3f s\n",
               phase[0], phase[1], phase[2], phase[2] > 0 ? rays / phase[2] * 1e-6 : 0.0, phase[5],
               phase[3], phase[4], total);
  rusage self{};
  ::getrusage(RUSAGE_SELF, &self);
  if (writerPeakKb > 0)
    std::fprintf(stderr,
                 "memory       peak %.1f MB here + %.1f MB in the image writer process (they run "
                 "at the same time): %.1f MB\n",
                 self.ru_maxrss / 1024.0, writerPeakKb / 1024.0,
                 (self.ru_maxrss + writerPeakKb) / 1024.0);
  else
    std::fprintf(stderr, "memory       peak %.1f MB\n", self.ru_maxrss / 1024.0);
}

// The course's grid options, checked before anything is loaded: counts[0] == 0 when not given.
bool ParseGridOptions(const RenderCommandOptions& o, RenderMode mode, int grid[3],
                      bool* visualize) {
  grid[0] = grid[1] = grid[2] = 0;
  *visualize = !o.visualizeGrid.empty();
  std::string error;
  int hint[3] = {0, 0, 0};
  if (!o.grid.empty() && !mitgrid::ParseCellCounts(o.grid, hint, &error)) {
    std::fprintf(stderr, "csgrt render: --grid %s: %s\n", o.grid.c_str(), error.c_str());
    return false;
  }
  if (*visualize && !mitgrid::ParseCellCounts(o.visualizeGrid, grid, &error)) {
    std::fprintf(stderr, "csgrt render: --visualize-grid %s: %s\n", o.visualizeGrid.c_str(),
                 error.c_str());
    return false;
  }
  if (*visualize && !o.grid.empty() &&
      (hint[0] != grid[0] || hint[1] != grid[1] || hint[2] != grid[2])) {
    std::fprintf(stderr, "csgrt render: --grid %s and --visualize-grid %s name different grids\n",
                 o.grid.c_str(), o.visualizeGrid.c_str());
    return false;
  }
  if (*visualize && mode == RenderMode::kId) {
    std::fprintf(stderr,
                 "csgrt render: --visualize-grid shows the grid's cells in color, distance or "
                 "normal mode, not id\n");
    return false;
  }
  if (!*visualize) std::copy(hint, hint + 3, grid);
  return true;
}

void PrintGridStats(const mitgrid::Grid& g, const mitgrid::InsertStats& in, bool visualized,
                    const mitgrid::GridViewStats& gs) {
  std::fprintf(stderr,
               "grid         %d x %d x %d = %zu cells over %s .. %s; %zu occupied, %llu entries "
               "(at most %d in a cell)\n",
               g.nx(), g.ny(), g.nz(), g.CellCount(), ToString(g.box().lo).c_str(),
               ToString(g.box().hi).c_str(), g.OccupiedCells(),
               static_cast<unsigned long long>(g.Entries()), g.MaxCount());
  std::fprintf(stderr,
               "inserted     %zu spheres, %zu triangles, %zu boxes of other objects, %zu planes "
               "left out (infinite); %zu cell entries\n",
               in.spheres, in.triangles, in.transformedBoxes, in.planesSkipped, in.cellsMarked);
  if (!visualized) {
    std::fprintf(stderr,
                 "grid rays    none: the grid is a hint, the BVH rendered the image (counters "
                 "above)\n");
    return;
  }
  const uint64_t rays = gs.primaryRays + gs.shadowRays;
  std::fprintf(stderr,
               "grid rays    %llu primary (%llu reached an occupied cell), %llu shadow; %llu "
               "cells traversed (%.2f per ray)\n",
               static_cast<unsigned long long>(gs.primaryRays),
               static_cast<unsigned long long>(gs.hits),
               static_cast<unsigned long long>(gs.shadowRays),
               static_cast<unsigned long long>(gs.cellsTraversed),
               rays ? static_cast<double>(gs.cellsTraversed) / rays : 0.0);
}

// The camera an OpenSCAD model sets ($vp variables) and the command line's OpenSCAD view
// options, as openscad combines them: --camera wins; otherwise the model's view is kept (with
// --projection), and --viewall/--autocenter give way to it with openscad's warning.
bool OpenScadViewFor(const RenderCommandOptions& o, const Scene& scene, OpenScadView* view) {
  const bool flags = !o.camera.empty() || !o.projection.empty() || o.viewall || o.autocenter;
  if (!flags) return false;
  if (view->camera.empty() && !scene.modelCamera.empty()) {
    view->camera = scene.modelCamera;
    view->fovDegrees = scene.modelFovDegrees;
    if (view->viewall || view->autocenter) {
      static bool said = false;
      if (!said)
        std::fprintf(stderr, "%s: warning: Viewall and autocenter disabled in favor of $vp*\n",
                     scene.path.c_str());
      said = true;
      view->viewall = view->autocenter = false;
    }
  }
  return true;
}

// The writer process for the first image; every later one (an animation's) is encoded here,
// by the module a thread loads while the next frame renders.
struct Encoder {
  ImageWriterProcess writer;
  bool firstUsed = false;
};

// The course's grid of a render: its cell counts (0: none) and whether it is the view.
struct GridRequest {
  int counts[3] = {0, 0, 0};
  bool visualize = false;
};

// The files one render writes: the image, and the course's pictures of its samples and filter
// (each optional; a still may ask for the pictures alone).
struct Outputs {
  std::optional<OutputFile> image, samples, filter;
};

// Renders one loaded scene into its outputs: compile, camera, render, write, commit. 0, or the
// exit status of an interruption or a bad setting. t0 and t1: when its loading began and ended.
// In a job, every rank calls it for the image (share kTiles), or each for its own frame
// (kWholeFrame: rank 0 writes its own, the others send theirs); *info describes the image.
int RenderImage(const RenderCommandOptions& o, RenderMode mode, OpenScadView view, Scene scene,
                Outputs& outputs, const SamplingRequest& sampling, Encoder& encoder,
                const SignalGuard& signals, const GridRequest& gridRequest, Clock::time_point t0,
                Clock::time_point t1, const Job& job, Share share, FrameInfo* info) {
  const int* gridCounts = gridRequest.counts;
  const bool visualizeGrid = gridRequest.visualize;
  const bool root = job.Root();
  OutputFile* out = outputs.image ? &*outputs.image : nullptr;
  // --bounces/--weight on a scene where no ray recurses: said once (an animation's every frame
  // has the same materials), and an error under --werror like every warning. Not for the MIT
  // course's scenes: its command lines give -bounces and -weight to every scene alike.
  if (std::string w = UnusedRecursionWarning(scene, o.bouncesGiven, o.weightGiven);
      !w.empty() && scene.format != "mit6837") {
    static bool said = false;
    if (root && !said) std::fprintf(stderr, "csgrt: <command line>: warning: %s\n", w.c_str());
    said = true;
    scene.warnings.push_back({SourceLoc{"<command line>", 0, 0}, w});
  }
  if (share == Share::kTiles)
    OnRootFirst(job, [&] { CheckSceneWarnings(o.sceneOptions, scene, stderr); });
  else
    CheckSceneWarnings(o.sceneOptions, scene, root ? stderr : nullptr);
  const CsgTree tree = CompileSceneTree(scene);
  const auto t2 = Clock::now();
  const double cpuAtRender = ProcessCpuSeconds();
  if (o.shadeBack) scene.shadeBack = true;
  // OpenSCAD's camera options, for any scene; an OpenSCAD model's lights follow its camera.
  if (OpenScadViewFor(o, scene, &view))
    ApplyOpenScadView(view, tree.Bounds(), scene, scene.format == "openscad");

  RenderSettings settings;
  ApplyToSettings(o, scene, mode, IsFloatOutput(o.output), &settings);
  if (sampling.samplerGiven) settings.sampler = sampling.sampler;
  if (sampling.filterGiven) settings.filter = sampling.filter;
  if (std::string why = CheckSampleCount(settings.sampler, settings.samples); !why.empty()) {
    std::fprintf(stderr, "csgrt render: --samples %d --sampler %s: %s\n", settings.samples,
                 ToString(settings.sampler), why.c_str());
    return 2;
  }
  const SceneLimits limits = ToLoadOptions(o.sceneOptions).limits;
  for (const auto& [zoom, what] : {std::pair{sampling.samplesZoom, "--render-samples"},
                                   std::pair{sampling.filterZoom, "--render-filter"}})
    if (zoom && (int64_t{settings.width} * zoom + 1 > limits.maxWidth ||
                 int64_t{settings.height} * zoom + 1 > limits.maxHeight ||
                 (int64_t{settings.width} * zoom + 1) * (int64_t{settings.height} * zoom + 1) >
                     limits.maxPixels)) {
      std::fprintf(stderr,
                   "csgrt render: %s: a %d x %d image zoomed %d times exceeds %dx%d (at most "
                   "%lld pixels)\n",
                   what, settings.width, settings.height, zoom, limits.maxWidth, limits.maxHeight,
                   static_cast<long long>(limits.maxPixels));
      return 2;
    }
  if (!scene.cameraGiven)
    scene.camera = FrameBounds(scene.camera, tree.Bounds(),
                               static_cast<double>(settings.width) / settings.height);
  std::atomic<uint64_t> tilesDone{0};
  settings.cancel = &g_cancel;
  settings.tilesDone = &tilesDone;
  ImageWriterProcess* writer = encoder.firstUsed || !out ? nullptr : &encoder.writer;
  // The module's loading is the longest task of a small render: give it a core of its own.
  if (writer && writer->Running())
    settings.holdExtraThreads = [writer](int ms) { return writer->StillLoading(ms); };
  RenderStats rs;
  Image img;
  // The course's grid: built for the view (and, as a hint, for --stats after the render).
  std::optional<mitgrid::Grid> grid;
  mitgrid::InsertStats gridInserted;
  mitgrid::GridViewStats gridView;
  const Renderer renderer(scene, tree, settings);
  const PixelEncoding encoding = mode == RenderMode::kColor && !scene.linearOutput
                                     ? PixelEncoding::kSrgb
                                     : PixelEncoding::kLinear;
  if (info) {
    info->width = settings.width;
    info->height = settings.height;
    info->channels = renderer.Channels();
    info->encoding = encoding;
  }
  // A rank of a job that does not write: render its share, hand it over, done. (The course's grid
  // view is rank 0's alone.)
  if (!root) {
    if (share == Share::kTiles && (visualizeGrid || o.output.empty())) return 0;
    if (share == Share::kTiles) {
      RenderAcrossRanks(renderer, *job.mpi, &rs);
      return signals.Interrupted() ? signals.ExitCode() : 0;
    }
    if (visualizeGrid) {
      grid.emplace(mitgrid::BuildSceneGrid(scene, gridCounts[0], gridCounts[1], gridCounts[2],
                                           &gridInserted));
      img = mitgrid::RenderGridView(scene, *grid, settings, &gridView);
    } else {
      img = renderer.Render(&rs);
    }
    const bool interrupted = signals.Interrupted() || rs.cancelled;
    SendImage(*job.mpi, interrupted ? -1 : info->frame, img);
    return interrupted ? signals.ExitCode() : 0;
  }
  const ProgressBar::Style progress = ProgressBar::ForStderr(job.mpi != nullptr);
  if (visualizeGrid) {
    try {
      grid.emplace(mitgrid::BuildSceneGrid(scene, gridCounts[0], gridCounts[1], gridCounts[2],
                                           &gridInserted));
    } catch (const std::invalid_argument& e) {
      std::fprintf(stderr, "csgrt render: %s: %s\n", o.scene.c_str(), e.what());
      return 2;
    }
    ProgressBar bar(&tilesDone, static_cast<uint64_t>(settings.height), progress);
    if (!signals.Interrupted()) img = mitgrid::RenderGridView(scene, *grid, settings, &gridView);
  } else if (out) {
    ProgressBar bar(&tilesDone, renderer.TileCount(), progress);
    // Every rank takes part in a shared render, interrupted or not, so none waits for another.
    if (share == Share::kTiles)
      img = RenderAcrossRanks(renderer, *job.mpi, &rs);
    else if (!signals.Interrupted())
      img = renderer.Render(&rs);
  }
  const auto t3 = Clock::now();
  const double renderCpu = ProcessCpuSeconds() - cpuAtRender;
  if (rs.unweightedPixels > 0)
    std::fprintf(stderr,
                 "csgrt render: warning: filter %s is narrower than the samples' spacing: %llu "
                 "pixel(s) had no sample of non-zero weight and took their own samples' "
                 "average\n",
                 ToString(settings.filter).c_str(),
                 static_cast<unsigned long long>(rs.unweightedPixels));
  if (signals.Interrupted() || rs.cancelled) {
    std::fprintf(stderr, "csgrt render: interrupted; %s left as it was\n",
                 out ? out->path().c_str() : "every output");
    return signals.ExitCode();
  }
  const bool viaWriter = writer && writer->Running();
  double waitedForModule = 0;
  if (!viaWriter) {
    GetImageModule();  // waits for the load PreloadImageModule started, if it is still running
    waitedForModule = Seconds(t3, Clock::now());
  }
  if (out) {
    const bool written = out->Write(img, encoding, viaWriter ? writer : nullptr, &g_cancel);
    if (viaWriter) waitedForModule = writer->SecondsWaitedForModule();
    encoder.firstUsed = true;
    if (!written || signals.Interrupted()) {
      out->Discard();
      std::fprintf(stderr, "csgrt render: interrupted; %s left as it was\n", out->path().c_str());
      return signals.ExitCode();
    }
    out->Commit();
  }
  // The course's pictures of the samples (their colours: the image's encoding) and of the
  // filter's weights (values, not colours: linear), encoded here (the writer takes one image).
  if (outputs.samples) {
    outputs.samples->Write(renderer.RenderSamples(sampling.samplesZoom), encoding);
    outputs.samples->Commit();
  }
  if (outputs.filter) {
    outputs.filter->Write(renderer.RenderFilter(sampling.filterZoom), PixelEncoding::kLinear);
    outputs.filter->Commit();
  }
  const auto t4 = Clock::now();
  std::string gridMissing;  // why a hinted grid has no cells, for --stats
  if (o.stats && !visualizeGrid && gridCounts[0] > 0) {
    try {
      grid.emplace(mitgrid::BuildSceneGrid(scene, gridCounts[0], gridCounts[1], gridCounts[2],
                                           &gridInserted));
    } catch (const std::invalid_argument& e) {
      gridMissing = e.what();
    }
  }
  if (o.stats && out) {
    const double phase[6] = {Seconds(t0, t1), Seconds(t1, t2), Seconds(t2, t3),
                             Seconds(t3, t4), waitedForModule, renderCpu};
    if (visualizeGrid) {  // the grid view's rays, so the totals and the ray rate are its own
      rs.samplesPerPixel = gridView.samplesPerPixel;
      rs.primaryRays = gridView.primaryRays;
      rs.shadowRays = gridView.shadowRays;
      rs.threads = 1;
      rs.tiles = static_cast<uint64_t>(settings.height);  // one row at a time
    }
    PrintStats(scene, tree, settings, rs, phase, viaWriter ? writer->WriterPeakKb() : 0);
    if (grid) PrintGridStats(*grid, gridInserted, visualizeGrid, gridView);
    if (!gridMissing.empty()) std::fprintf(stderr, "grid         none: %s\n", gridMissing.c_str());
  }
  return 0;
}

// Writes a frame another rank rendered, as RenderImage writes its own.
void WriteReceivedFrame(const RenderCommandOptions& o, const Image& img, int frame,
                        PixelEncoding encoding) {
  OutputFile file(FramePath(o.output, frame));
  file.Write(img, encoding);
  file.Commit();
}

// --frames N: frames first..last of N, each at $t = i / N, into the output pattern's names. In a
// job with at least as many frames as ranks, each rank renders whole frames (round by round,
// rank r the r-th of each round) and rank 0 writes them; otherwise every frame is shared out by
// tiles.
int RenderAnimation(const RenderCommandOptions& o, RenderMode mode, const OpenScadView& view,
                    const LoadOptions& loadOptions, Encoder& encoder, const SignalGuard& signals,
                    const GridRequest& grid, const SamplingRequest& sampling, const Job& job) {
  int first = 0, last = o.frames - 1;
  if (!o.frameRange.empty()) ParseFrameRange(o.frameRange, o.frames, &first, &last);
  std::vector<int> todo;
  // Rank 0 alone looks at the output folder (the others may not share its file system).
  auto out = std::make_unique<Outputs>();
  OnRootFirst(job, [&] {
    for (int i = first; i <= last; ++i) {
      const std::string path = FramePath(o.output, i);
      if (o.resume) {
        const int stale = RemoveStaleTemporaries(path);
        if (stale > 0)
          std::fprintf(stderr, "csgrt render: removed %d unfinished temporary file(s) of %s\n",
                       stale, path.c_str());
        if (FrameExists(path)) continue;
      }
      todo.push_back(i);
    }
    const int total = last - first + 1;
    if (o.resume)
      std::fprintf(stderr, "csgrt render: --resume: %d of %d frame(s) already written, %zu to go\n",
                   total - static_cast<int>(todo.size()), total, todo.size());
    // The output folder is checked before the model is converted or any frame renders.
    if (!todo.empty()) out->image.emplace(FramePath(o.output, todo.front()));
  });
  if (job.mpi) todo = job.mpi->Agree(todo);
  if (todo.empty()) return 0;
  if (!job.Root()) out.reset();
  const auto t0 = Clock::now();
  std::optional<SceneAnimation> animation;
  OnRootFirst(job, [&] { animation.emplace(o.scene, loadOptions, o.frames); });
  if (!animation) {
    LoadOptions quiet = loadOptions;
    quiet.printWarnings = false;  // rank 0 printed them
    animation.emplace(o.scene, quiet, o.frames);
  }
  const int ranks = job.mpi ? job.mpi->Size() : 1;
  const int rank = job.mpi ? job.mpi->Rank() : 0;
  const bool byFrames = job.mpi && todo.size() >= static_cast<size_t>(ranks);
  const Share share = !job.mpi ? Share::kAlone : byFrames ? Share::kWholeFrame : Share::kTiles;
  const size_t step = byFrames ? static_cast<size_t>(ranks) : 1;
  size_t written = 0;
  for (size_t base = 0; base < todo.size(); base += step) {
    const size_t k = base + (byFrames ? static_cast<size_t>(rank) : 0);
    int status = 0;
    FrameInfo info;
    if (k < todo.size()) {
      const int frame = todo[k];
      info.frame = frame;
      const auto start = k == 0 ? t0 : Clock::now();
      if (job.Root() && !out) {
        out = std::make_unique<Outputs>();
        out->image.emplace(FramePath(o.output, frame));
      }
      Outputs none;
      Scene scene = animation->Frame(frame);
      const auto loaded = Clock::now();
      status = RenderImage(o, mode, view, std::move(scene), out ? *out : none, sampling, encoder,
                           signals, grid, start, loaded, job, share, &info);
      if (status == 0 && job.Root())
        std::fprintf(stderr, "csgrt render: frame %d ($t = %.17g) -> %s (%zu of %zu)\n", frame,
                     animation->Time(frame), out->image->path().c_str(), ++written, todo.size());
      out.reset();
      // The writer encodes one image; the rest load the module here, while the next renders.
      if (k == 0 && job.Root()) PreloadImageModule();
    }
    // The other ranks' frames of this round, written by rank 0 as they come.
    if (byFrames && job.Root())
      for (int r = 1; r < ranks && base + static_cast<size_t>(r) < todo.size(); ++r) {
        int frame = -1;
        const Image img = RecvImage(*job.mpi, r, info.width, info.height, info.channels, &frame);
        if (frame < 0 || status != 0) {  // that rank (or this one) was interrupted
          if (status == 0) status = signals.ExitCode();
          continue;
        }
        WriteReceivedFrame(o, img, frame, info.encoding);
        std::fprintf(stderr, "csgrt render: frame %d ($t = %.17g) -> %s (%zu of %zu, rank %d)\n",
                     frame, animation->Time(frame), FramePath(o.output, frame).c_str(), ++written,
                     todo.size(), r);
      }
    // Every rank goes on only if rank 0 does (an interruption anywhere ends the round for all).
    status = AgreeStatus(job, status);
    if (status != 0) return status;
  }
  return 0;
}

int Run(const RenderCommandOptions& o) {
  RenderMode mode;
  if (!ParseRenderMode(o.mode, &mode)) {
    std::fprintf(stderr, "csgrt render: unknown --mode \"%s\" (color, distance, normal, id)\n",
                 o.mode.c_str());
    return 2;
  }
  const LoadOptions loadOptions = ToLoadOptions(o.sceneOptions);
  const SceneLimits& limits = loadOptions.limits;
  if (!o.imgsize.empty()) {
    const int64_t w = o.imgsize[0], h = o.imgsize[1];
    if (w < 1 || h < 1 || w > limits.maxWidth || h > limits.maxHeight || w * h > limits.maxPixels) {
      std::fprintf(stderr,
                   "csgrt render: --imgsize %lldx%lld is outside 1x1 .. %dx%d (at most %lld "
                   "pixels)\n",
                   static_cast<long long>(w), static_cast<long long>(h), limits.maxWidth,
                   limits.maxHeight, static_cast<long long>(limits.maxPixels));
      return 2;
    }
  }
  if (o.bouncesGiven && o.bounces < 0) {
    std::fprintf(stderr, "csgrt render: --bounces must be 0 or more, got %d\n", o.bounces);
    return 2;
  }
  if (o.weightGiven && !(o.weight >= 0 && o.weight <= 1)) {
    std::fprintf(stderr, "csgrt render: --weight must be in [0, 1], got %g\n", o.weight);
    return 2;
  }
  if (o.samples < 0 || o.samples > limits.maxSamples) {
    std::fprintf(stderr, "csgrt render: --samples must be 1 .. %d\n", limits.maxSamples);
    return 2;
  }
  if (o.frames == 0 && (!o.frameRange.empty() || o.resume)) {
    std::fprintf(stderr, "csgrt render: %s applies to an animation: give --frames N\n",
                 o.resume ? "--resume" : "--frame-range");
    return 2;
  }
  if (o.frames > 0) {
    if (!HasFramePlaceholder(o.output)) {
      std::fprintf(stderr,
                   "csgrt render: an animation's output needs '#' in its file name for the frame "
                   "number (e.g. frame_####.png), got \"%s\"\n",
                   o.output.c_str());
      return 2;
    }
    if (!o.frameRange.empty()) {
      int a, b;
      try {
        ParseFrameRange(o.frameRange, o.frames, &a, &b);
      } catch (const std::invalid_argument& e) {
        std::fprintf(stderr, "csgrt render: %s\n", e.what());
        return 2;
      }
    }
  }

  GridRequest grid;
  if (!ParseGridOptions(o, mode, grid.counts, &grid.visualize)) return 2;
  SamplingRequest sampling;
  if (!ParseSampling(o, mode, &sampling)) return 2;
  if (o.output.empty() && !sampling.samplesZoom && !sampling.filterZoom) {
    std::fprintf(stderr,
                 "csgrt render: no image to write: give -o/--output (or --render-samples, "
                 "--render-filter)\n");
    return 2;
  }
  if (o.frames > 0 && (sampling.samplesZoom || sampling.filterZoom)) {
    std::fprintf(stderr,
                 "csgrt render: --render-samples and --render-filter draw one image's samples "
                 "and filter: not with --frames\n");
    return 2;
  }

  if (o.frames == 0 && !o.output.empty() && mode == RenderMode::kDistance &&
      IsFloatOutput(o.output) &&
      (sampling.samplerGiven ||
       (sampling.filterGiven && sampling.filter.kind != FilterKind::kNone))) {
    std::fprintf(stderr,
                 "csgrt render: --sampler and --filter do not apply to raw distances (%s: one "
                 "sample through each pixel's centre)\n",
                 o.output.c_str());
    return 2;
  }
  SignalGuard signals;

  OpenScadView view;
  try {
    if (!o.camera.empty()) view.camera = ParseOpenScadCamera(o.camera);
    if (!o.projection.empty()) view.orthographic = ParseOpenScadProjectionIsOrtho(o.projection);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "csgrt render: %s\n", e.what());
    return 2;
  }
  view.viewall = o.viewall;
  view.autocenter = o.autocenter;

  // Started by an MPI launcher (mpirun, srun): this process is one rank of a job. Only rank 0
  // writes, so only it has an image writer, forked before MPI_Init as the writer must be.
  const MpiLaunch launch = DetectMpiLaunch();
  const bool inJob = launch.detected && launch.size != 1;
  if (inJob && !BuiltWithMpi()) {
    if (launch.rank == 0)
      std::fprintf(stderr,
                   "csgrt render: started by an MPI launcher (%s is set), but this csgrt was built "
                   "without MPI: each process would render the whole image on its own. Rebuild "
                   "with MPI (Debian: libopenmpi-dev), or run csgrt without mpirun\n",
                   launch.launcher.c_str());
    return 2;
  }
  const bool writes = !inJob || launch.rank == 0;

  // The image module (OpenImageIO and its ~260 libraries) loads while the scene is read and
  // rendered, in a writer process forked now, while this one has a single thread
  // (render/image/image_writer_process.h says why not a thread); the write waits for it only if it
  // is not ready by then. Without a writer, a thread here loads it.
  Encoder encoder;
  auto startWriter = [&] {
    if (writes && !encoder.writer.Start()) PreloadImageModule();
  };
  Job job;
  if (inJob) {
    startWriter();
    std::string error;
    if (!MpiSession::Get().Join(&error)) {
      std::fprintf(stderr, "csgrt render: %s\n", error.c_str());
      return 2;
    }
    if (MpiSession::Get().Size() > 1) job.mpi = &MpiSession::Get();
  }

  // A still's outputs are checked (type, folder, permission) before anything is loaded or
  // rendered, by rank 0 before any rank renders; an animation checks its first frame's.
  Outputs still;
  try {
    if (o.frames == 0)
      OnRootFirst(job, [&] {
        if (!o.output.empty()) still.image.emplace(o.output);
        if (sampling.samplesZoom) still.samples.emplace(o.renderSamples[0]);
        if (sampling.filterZoom) still.filter.emplace(o.renderFilter[0]);
      });
    if (!inJob) startWriter();

    if (o.frames > 0)
      return RenderAnimation(o, mode, view, loadOptions, encoder, signals, grid, sampling, job);
    const auto t0 = Clock::now();
    Scene scene;
    // Rank 0 reads first and says what is wrong; the others read the same files after it.
    OnRootFirst(job, [&] { scene = LoadScene(o.scene, loadOptions); });
    if (!job.Root()) {
      LoadOptions quiet = loadOptions;
      quiet.printWarnings = false;
      scene = LoadScene(o.scene, quiet);
    }
    const auto t1 = Clock::now();
    return RenderImage(o, mode, view, std::move(scene), still, sampling, encoder, signals, grid, t0,
                       t1, job, job.mpi ? Share::kTiles : Share::kAlone, nullptr);
  } catch (const QuietExit& e) {
    return e.status;
  }
}

}  // namespace

Command AddRenderCommand(CLI::App& app) {
  auto opts = std::make_shared<RenderCommandOptions>();
  CLI::App* sub = app.add_subcommand("render", "Render a scene to an image (PNG, EXR, TGA, JPEG)");
  sub->add_option("scene", opts->scene, "Scene file (JSON, OpenSCAD .csg/.scad or MIT 6.837)")
      ->required();
  sub->add_option("-o,--output", opts->output,
                  "Output image; the type comes from the extension (.png .exr .tga .jpg); "
                  "required unless --render-samples or --render-filter is given");
  sub->add_option("--imgsize", opts->imgsize, "Image size W,H (default: the scene's)")
      ->delimiter(',')
      ->expected(2);
  sub->add_option("--mode", opts->mode,
                  "color (shaded), distance (white near .. black far; raw distances in .exr), "
                  "normal (world normal as RGB), id (a colour per surface)")
      ->capture_default_str();
  sub->add_option("--depth-range", opts->depthRange,
                  "Distance view: NEAR,FAR of the grey ramp (default: the scene's bounds)")
      ->delimiter(',')
      ->expected(2);
  sub->add_option("--samples", opts->samples,
                  "Samples per pixel (default: the scene's; the stratified sampler rounds up to a "
                  "grid)")
      ->check(CLI::PositiveNumber);
  // Sampling and reconstruction (render/sampling.h).
  sub->add_option("--sampler", opts->sampler,
                  "stratified (default: one jittered sample per cell of a grid), random, uniform "
                  "(a regular sqrt(N) x sqrt(N) grid) or jittered (sqrt(N) x sqrt(N) cells); "
                  "uniform and jittered need a square N");
  sub->add_option("--filter", opts->filter,
                  "Reconstruction filter: box:R, tent:R or gaussian:SIGMA (pixels; the support "
                  "may span neighbouring pixels), or none (default: each pixel the average of its "
                  "own samples)");
  sub->add_option("--render-samples", opts->renderSamples,
                  "FILE ZOOM: also write the samples' positions and colours, each pixel ZOOM x "
                  "ZOOM (the MIT 6.837 course's picture)")
      ->expected(2);
  sub->add_option("--render-filter", opts->renderFilter,
                  "FILE ZOOM: also write the filter's weights around the centre pixel, each pixel "
                  "ZOOM x ZOOM (the MIT 6.837 course's picture)")
      ->expected(2);
  AddSceneOptions(sub, &opts->sceneOptions);
  sub->add_option("--camera", opts->camera,
                  "OpenSCAD's camera: eyex,eyey,eyez,centerx,centery,centerz or "
                  "translatex,y,z,rotx,y,z,dist (degrees); +Z up, 22.5 degree field of view");
  sub->add_option("--projection", opts->projection, "OpenSCAD's projection: o (ortho) or p");
  sub->add_flag("--viewall", opts->viewall, "Fit the model's bounds in the view (OpenSCAD)");
  sub->add_flag("--autocenter", opts->autocenter,
                "Look at the centre of the model's bounds (OpenSCAD)");
  sub->add_flag(
      "--shade-back", opts->shadeBack,
      "Shade back faces (MIT 6.837 scenes show them black without it; other formats always "
      "shade them)");
  sub->add_option("--threads", opts->threads,
                  "Threads (default: all cores); the image is the same for any count")
      ->check(CLI::NonNegativeNumber);
  sub->add_flag("--no-shadows", opts->noShadows, "Do not cast shadow rays");
  sub->add_option_function<int>(
      "--bounces",
      [opts](int n) {
        opts->bounces = n;
        opts->bouncesGiven = true;
      },
      "Deepest reflected/refracted ray (default: 0 for MIT 6.837 scenes, 5 otherwise)");
  sub->add_option_function<double>(
      "--weight",
      [opts](double w) {
        opts->weight = w;
        opts->weightGiven = true;
      },
      "Smallest contribution a secondary ray is traced for, in [0, 1] (default: 0 for MIT "
      "6.837 scenes, 1/255 otherwise)");
  sub->add_option("--frames", opts->frames,
                  "Render an animation of N frames, frame i at $t = i / N (OpenSCAD's $t, JSON "
                  "keyframes); the output's '#'s become the frame number (frame_####.png)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--frame-range", opts->frameRange,
                  "With --frames: render frames FIRST:LAST only (inclusive)");
  sub->add_flag("--resume", opts->resume,
                "With --frames: skip frames whose image is already written (each is written "
                "whole or not at all), and remove what a killed run left");
  sub->add_flag("--stats", opts->stats,
                "Print rays cast, work per ray, what compilation left out and time per phase");
  sub->add_option("--grid", opts->grid,
                  "NX,NY,NZ: the course's acceleration grid, a hint (the BVH renders the same "
                  "image); --stats reports its cells");
  sub->add_option("--visualize-grid", opts->visualizeGrid,
                  "NX,NY,NZ: render the course's grid view instead: the first occupied cell's "
                  "entered face, coloured by its number of objects");
  return {sub, [opts] { return Run(*opts); }};
}

}  // namespace csgrt::cli
