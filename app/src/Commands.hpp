#pragma once

#include <string>
#include <vector>

namespace bauvox::app {

/// `bauvox render SCENE -o OUT.png [--size WxH] [--reference]`. @returns the exit code.
int runRender(std::vector<std::string> args);
/// `bauvox animate SCENE -o OUT.mp4|OUT_%04d.png [--fps N] [--size WxH] [--frames A:B]`: the
/// scene's animation, frames split over MPI ranks when launched under mpirun.
int runAnimate(std::vector<std::string> args);
/// `bauvox bench SCENE [--size WxH] [--frames N]`: a benchmark printing one JSON line.
int runBench(std::vector<std::string> args);
/// `bauvox samples DIR`.
int runSamples(std::vector<std::string> args);
/// `bauvox info FILE [--json]`: what a file holds.
int runInfo(std::vector<std::string> args);
/// `bauvox import IN -o OUT.vdb|.h5 [...]`: volume files (HDF5, VDB, NRRD, ...) and measurements
/// (point clouds, georadar) into a bauvox volume file.
int runImport(std::vector<std::string> args);
/// `bauvox register [VOLUME] --points CP.csv [--model M] [-o OUT.vdb] [--json]`.
int runRegister(std::vector<std::string> args);
/// `bauvox view [SCENE] [--screenshot FILE.png] [--size WxH]`: the Qt viewer.
int runView(std::vector<std::string> args);
/// True when a window system is reachable (an X11 or Wayland display, or a Qt platform chosen
/// explicitly), so the viewer can open.
bool displayAvailable();

}  // namespace bauvox::app
