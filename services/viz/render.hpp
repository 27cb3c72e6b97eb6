#pragma once
// A top view of recorded viz/scene samples, drawn with common/plot: every primitive's outline
// projected on the ground plane (x forward, y left), equal scales on both axes. For a picture
// of the scene without Foxglove. Offline use only.

#include <string>
#include <vector>

#include "foxglove_types.h"
#include "common/plot/figure.hpp"

namespace walk::viz {

/// The ground-plane outlines of a scene's primitives as plot series (cubes: the hull of their
/// corners; spheres and cylinders: circles; lines as drawn; arrows: shaft and head).
std::vector<plot::Series> topView(const foxglove::SceneUpdate& scene);

/// Draws `scenes` side by side into one PNG, each titled by `titles`; the same limits for all,
/// chosen to hold every outline with equal metres per pixel on both axes.
void renderTopViews(const std::vector<foxglove::SceneUpdate>& scenes, const std::vector<std::string>& titles,
                    const std::string& png_path);

}  // namespace walk::viz
