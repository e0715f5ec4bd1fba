// Modes 1 and 2 of the prototype and their siblings: accumulation (the integral of the value
// along the segment), maximum, minimum and average, each followed by the transfer function.
// Mirrors integrateAlongRay in ReferenceRenderer.cpp. NaN and hidden samples carry no data.

/// Samples per block check in the maximum and minimum loops: on a GPU without real branches
/// (llvmpipe) the check costs about a third of a sample, so it is made once per group of samples.
const int SAMPLES_PER_CHECK = 4;

/// One step of the maximum (minimum) walk at sample k < n - 1 (see integrateAlongRay): past the
/// block holding it when no sample there can beat the extreme, else SAMPLES_PER_CHECK samples.
void extremeWalkStep(int i, Segment s, vec3 direction, int reduction, bool masked, vec3 inverseDirection, ivec3 blocks, int n,
                     inout int k, inout float extreme, inout float weightSum) {
    float t = fullStepSample(s.t0, k);
    ivec3 block = skipBlockAt(i, s, blocks, t);
    vec2 range = skipRange(i, block);
    if (reduction == REDUCE_MAXIMUM ? range.y <= extreme : range.x >= extreme) {
        k = lastSampleInBlock(i, s, inverseDirection, block, k, n) + 1;
        return;
    }
    for (int j = 0; j < SAMPLES_PER_CHECK; ++j) {
        float v;
        if (k + j < n - 1 && keptValue(i, s, direction, fullStepSample(s.t0, k + j), masked, v)) {
            weightSum += u_step;
            extreme = reduction == REDUCE_MINIMUM ? min(extreme, v) : max(extreme, v);
        }
    }
    k += SAMPLES_PER_CHECK;
}

/// `reduction` (REDUCE_*, the mode's AlongRayReduction) and `masked` are compile-time constants at
/// every call (the generated per-frame code), so each layer's loop is compiled for its own mode,
/// with the mask tests only where needed.
/// `skipEmpty` (a literal, maximum and minimum only): leave out blocks that cannot beat the extreme.
vec4 integrateAlongRay(int i, Segment s, vec3 direction, int reduction, bool masked, bool skipEmpty) {
    float len = s.t1 - s.t0;
    int n = sampleCount(len);
    float sum = 0.0;
    float weightSum = 0.0;
    const float largest = 3.402823e38;
    float extreme = reduction == REDUCE_MINIMUM ? largest : -largest;
    if (skipEmpty && (reduction == REDUCE_MAXIMUM || reduction == REDUCE_MINIMUM)) {
        // Empty-space skipping: a block where no sample can beat the running extreme is left out
        // (the result is the same; the CPU reference samples everything). Samples k < n - 1 span
        // whole steps (sampleLayout); the shorter last one follows the loop.
        vec3 inverseDirection = 1.0 / safeDirection(s.direction);
        ivec3 blocks = skipGrid(i);
        int k = 0;
        if (layerSkipsCoarse(i)) {
            // The coarse level: the walk goes per coarse cell (its samples k..kEnd); a cell that
            // cannot beat the extreme is left in one leap, the blocks of the others are walked.
            while (k < n - 1) {
                vec3 lo, hi;
                ivec3 cell = coarseCellAt(i, skipBlockAt(i, s, blocks, fullStepSample(s.t0, k)), blocks, lo, hi);
                int kEnd = lastSampleInBox(s, inverseDirection, lo, hi, k, n);
                vec2 coarse = coarseRange(i, cell);
                if (reduction == REDUCE_MAXIMUM ? coarse.y <= extreme : coarse.x >= extreme) {
                    k = kEnd + 1;
                    continue;
                }
                while (k <= kEnd) extremeWalkStep(i, s, direction, reduction, masked, inverseDirection, blocks, n, k, extreme, weightSum);
            }
        } else {
            while (k < n - 1) extremeWalkStep(i, s, direction, reduction, masked, inverseDirection, blocks, n, k, extreme, weightSum);
        }
        float t, w, v;
        sampleLayout(s.t0, len, n - 1, n, t, w);
        if (keptValue(i, s, direction, t, masked, v)) {
            weightSum += w;
            extreme = reduction == REDUCE_MINIMUM ? min(extreme, v) : max(extreme, v);
        }
    } else {
        for (int k = 0; k < n; ++k) {
            float t, w;
            sampleLayout(s.t0, len, k, n, t, w);
            float v;
            if (!keptValue(i, s, direction, t, masked, v)) continue;
            sum += v * w;
            weightSum += w;
            extreme = reduction == REDUCE_MINIMUM ? min(extreme, v) : max(extreme, v);
        }
    }
    if (!(weightSum > 0.0)) return vec4(0.0);
    float value = extreme;
    if (reduction == REDUCE_INTEGRAL) value = sum * u_layers[i].valueMap.w;
    else if (reduction == REDUCE_MEAN) value = sum / weightSum;
    return transfer(i, value);
}
