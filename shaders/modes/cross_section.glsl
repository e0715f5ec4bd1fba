// Mode 5: axis-aligned cut planes in the volume's local frame; the nearest enabled plane inside the
// (subset) box shows the transfer function's colour of the value there, opaque and unlit, with the
// layer's contour lines over it (modes/contours.glsl).
// Mirrors crossSectionHit in ReferenceRenderer.cpp.

bool crossSectionHit(int i, Segment s, vec3 direction, bool masked, out float tHit, out vec3 colour) {
    mat4 l = u_layers[i].buildingToLocal;
    vec3 o = (l * vec4(u_eye, 1.0)).xyz;
    vec3 d = mat3(l) * direction;
    bool found = false;
    int axis = 0;
    tHit = s.t1;
    for (int a = 0; a < 3; ++a) {
        if (u_layers[i].cutEnabled[a] == 0 || abs(d[a]) < 1e-12) continue;
        float t = (u_layers[i].cutPosition[a] - o[a]) / d[a];
        if (t < s.t0 || t > s.t1 || (found && t >= tHit)) continue;
        float v;
        if (!keptValue(i, s, direction, t, masked, v)) continue;
        tHit = t;
        colour = transfer(i, v).rgb;
        axis = a;
        found = true;
    }
    if (found && layerHasContours(i)) {
        // The plane's normal in the building frame: row `axis` of the building -> local map.
        vec3 n = normalize(vec3(l[0][axis], l[1][axis], l[2][axis]));
        colour = contourOver(i, colour, u_eye + tHit * direction, tHit, direction, n);
    }
    return found;
}
