// Contours: iso-lines of a layer (the contour source, sampled at the same building point) drawn on a
// layer's cut planes and threshold surfaces. At a surface point p with unit normal n the source's
// value v and building-space gradient g (central differences one source voxel wide) give the
// distance along the surface to the nearest level base + k step as |v - level| / |g - (g.n) n|;
// divided by the pixel's footprint at p's eye depth it is in pixels, and the line covers
// clamp(width / 2 + 0.5 - distance, 0, 1) of the pixel (a one-pixel smooth edge). No screen-space
// derivatives: the ray caster's control flow is not uniform. Mirrors contourOver in
// ReferenceRenderer.cpp.

// Generated per frame configuration (RaycastProgram.cpp): whether layer i draws contours (constant
// for a literal i), and the value of its contour source at building point p (NaN outside its box).
bool layerHasContours(int i);
float contourValue(int i, vec3 p);

/// The building-space size of one pixel at distance t along the unit ray `direction`.
float pixelFootprint(float t, vec3 direction) {
    return t * dot(direction, u_forward) * 2.0 * u_projection.x / u_viewport.y;
}

/// `colour` with layer i's contour line laid over it at building point p, distance t along the unit
/// ray `direction`, where the surface's unit normal is n.
vec3 contourOver(int i, vec3 colour, vec3 p, float t, vec3 direction, vec3 n) {
    if (!layerHasContours(i)) return colour;
    float v = contourValue(i, p);
    if (isnan(v)) return colour;
    vec4 levels = u_layers[i].contourLevels;  // base, step, width (pixels), difference spacing (m)
    float h = levels.w;
    vec3 g = vec3(0.0);
    for (int a = 0; a < 3; ++a) {
        vec3 e = vec3(0.0);
        e[a] = h;
        float up = contourValue(i, p + e), down = contourValue(i, p - e);
        if (isnan(up) && isnan(down)) return colour;
        g[a] = isnan(up) ? (v - down) / h : isnan(down) ? (up - v) / h : (up - down) / (2.0 * h);
    }
    float slope = length(g - dot(g, n) * n);
    if (!(slope > 0.0)) return colour;
    float k = floor((v - levels.x) / levels.y + 0.5);
    float distancePx = abs(v - (levels.x + k * levels.y)) / slope / pixelFootprint(t, direction);
    float cover = clamp(0.5 * levels.z + 0.5 - distancePx, 0.0, 1.0) * u_layers[i].contourColour.a;
    return mix(colour, u_layers[i].contourColour.rgb, cover);
}
