#pragma once
#include <string>
#include <utility>
#include <vector>

#include "imaging/imaging_options.h"
#include "imaging/mosaic/bundle/bundle_adjust.h"

namespace fleetmap::imaging::bundle {

/// Step 1: one set of intrinsics per camera key, every camera at its geotag.
void StartCameras(const PhotoSet& set, BundleResult* b);

/// What the pairs' image motion says against their GPS baselines: each
/// photo's height above the ground (from the scale) and heading.
struct PairVotes {
  std::vector<std::vector<double>> heights;                      // per photo, m
  std::vector<double> grounds;                                   // altitude - height, per vote
  std::vector<std::vector<std::pair<double, double>>> yaw;       // (angle, weight)
};

/// Tagged headings (`yaw`, ENU, rad; `known[i]` when tagged) that the
/// photo's own pairs contradict by more than a right angle are turned
/// round: `votes[i]` (PairVotes::yaw) are the headings its pairs' image
/// motion gives against their GPS baselines. A DJI strip flown back carried
/// yaws 180 degrees from what its images show, and its pairs with the
/// strips beside it were refused by the geotags. Returns how many turned.
int TurnContradictedHeadings(const std::vector<std::vector<std::pair<double, double>>>& votes,
                             const std::vector<char>& known, std::vector<double>* yaw);

/// Step 2.
PairVotes VotesFromPairs(const PhotoSet& set, const std::vector<PhotoPair>& pairs);

/// Step 3: the ground, each camera's height and attitude. The heights come
/// from the image scale wherever the altitudes disagree with it by more
/// than their stated accuracy (consumer altitudes drift), and photos taken
/// far from the survey's height or pointed obliquely are left out
/// (`left_out[i]` non-empty, the reason).
std::vector<std::string> PlaceCameras(const PhotoSet& set, const std::vector<PhotoPair>& pairs,
                                      const PairVotes& votes, const MosaicOptions& o,
                                      bool survey_photos_only, BundleResult* b);

}  // namespace fleetmap::imaging::bundle
