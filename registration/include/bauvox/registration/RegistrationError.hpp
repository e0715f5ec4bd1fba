#pragma once

#include "bauvox/core/Error.hpp"

namespace bauvox::registration {

/// The control points cannot determine the requested transform: too few pairs, coordinates that
/// are not finite, coincident points, or a collinear (rigid, similarity) or coplanar (affine) set.
/// The message says which and what to add; callers that read the points from a file wrap it in a
/// FileError naming that file.
class RegistrationError : public Error {
public:
    using Error::Error;
};

}  // namespace bauvox::registration
