#pragma once

#include <map>
#include <string>

#include <glm/mat4x4.hpp>

#include "bauvox/render/FrameSetup.hpp"
#include "gl/Handle.hpp"

namespace bauvox::render {

/// The mesh pass's program (shaders/mesh.vert + mesh.frag) with one setter per uniform group, so
/// no caller writes a uniform location (ShaderInterface.hpp has them).
class MeshPassProgram {
public:
    /// Compiles and links the program. @throws Error with the compiler log.
    MeshPassProgram();
    GLuint id() const noexcept { return program_.id(); }
    /// World -> clip and the eye (for the ray distance the pass writes).
    void setView(const glm::mat4& viewProjection, const glm::vec3& eye) const;
    void setLighting(const MeshLighting& lighting) const;
    void setMaterial(const MeshMaterial& material) const;
    /// Which pass draws: @p peelLayer -1 the opaque surfaces, k >= 0 translucent layer k; and the
    /// opacity cap of the parts drawn next (1, or Mesh::kXrayOpacity for x-rayed parts).
    void setPeeling(int peelLayer, float opacityCap) const;

private:
    gl::Program program_;
};

/// One ray-casting program (fullscreen.vert + raycast.frag with a frame configuration's generated
/// layer code) with one setter per uniform group.
class RaycastPassProgram {
public:
    /// Compiles and links the program for @p layerCode (generateLayerCode). @throws Error with the compiler log.
    explicit RaycastPassProgram(const std::string& layerCode);
    GLuint id() const noexcept { return program_.id(); }
    /// The primary rays, the viewport they span and world -> clip (for gl_FragDepth).
    void setRays(const PixelRays& rays, int width, int height, const glm::mat4& viewProjection) const;
    /// Building metres between samples.
    void setStep(float step) const;
    /// The mip level dense volumes and gradients are sampled at (FrameSetup::detailLevel).
    void setDetailLevel(float level) const;
    /// How many translucent layers the mesh pass peeled this frame (0 to kMaxTranslucentLayers).
    void setTranslucentLayers(int count) const;
    void setLighting(const MeshLighting& lighting) const;

private:
    gl::Program program_;
};

/// The ray-casting programs by their generated layer code: one per frame configuration, kept
/// while users switch between a few of them.
class RaycastProgramCache {
public:
    /// The program for @p layerCode, built on first use. @throws Error with the compiler log.
    const RaycastPassProgram& get(const std::string& layerCode);

private:
    std::map<std::string, RaycastPassProgram> programs_;
};

}  // namespace bauvox::render
