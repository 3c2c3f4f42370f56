// One image rendered by every rank of an MPI job, and an animation's frames shared out.
//
// Rank 0 keeps the queue of the image's tiles and hands them out as ranks ask (a rank asks
// again before its threads run dry, so a slow node takes fewer tiles and never holds the frame);
// every rank renders its tiles with its own threads and sends their pixels to rank 0, which
// renders too and assembles the image. A tile's pixels depend on its coordinates alone (the
// sample positions are functions of the pixel, a filter's margin is re-traced by the tile that
// needs it), so the image is byte for byte the one a single process renders.
#pragma once

#include "render/distributed/mpi_session.h"
#include "render/renderer.h"

namespace csgrt {

// Every rank calls it with the same renderer settings. Rank 0 returns the whole image and
// stats covering every rank (threads and counters summed, ranks = the job's size); the other
// ranks return an empty image and their own stats. On cancellation (a signal: launchers pass it
// to every rank) stats->cancelled is set on rank 0 and the pixels of the tiles not rendered are
// indeterminate: such an image is not for writing.
Image RenderAcrossRanks(const Renderer& renderer, const MpiSession& mpi, RenderStats* stats);

// An animation's frame sent whole from the rank that rendered it to rank 0 (SendImage), and
// received there from a given rank (RecvImage: the size is the job's; *frame, the number the
// sender gave).
void SendImage(const MpiSession& mpi, int frame, const Image& img);
Image RecvImage(const MpiSession& mpi, int source, int width, int height, int channels, int* frame);

}  // namespace csgrt
