#pragma once

#include "bauvox/core/Progress.hpp"

namespace bauvox::app {

/// A progress bar on stderr ("\r  resampling [##########          ]  48 %") when stderr is a
/// terminal; an empty callback otherwise, so logs and pipes stay clean. The bar is finished with
/// a newline when the stage changes or reaches 100 %.
ProgressCallback terminalProgress();

}  // namespace bauvox::app
