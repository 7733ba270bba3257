#pragma once
// Reading the requests that carry work: every field of each message checked in one place, before
// any job is queued, with messages in one style that name the proto field at fault
// (`options.sample_spacing_mm: must be finite and in (0, 1000] (0: 1)`). Zero fields take the
// engine's defaults; NaN and ±Inf are refused everywhere. Each throws wire::WireError.

#include <string>

#include "vfreg/fixture/model.hpp"
#include "vfreg/registration/by_mode.hpp"
#include "vfreg/v1/fixtures.pb.h"
#include "vfreg/v1/registration.pb.h"
#include "vfreg/wire/geometry.hpp"

namespace vfreg::service {

struct RegisterInput {
  geometry::PointSet fixed, moving;  // X, Y
  registration::ModeOptions options;
};
RegisterInput read_request(const v1::RegisterRequest& request, const wire::Limits& limits);

// The engine's options from RegisterRequest.mode and .options alone; `moving_points` bounds rank.
registration::ModeOptions mode_options(const v1::RegisterRequest& request,
                                       Eigen::Index moving_points);

struct CreateModelInput {
  std::string name;
  geometry::TriangleMesh mesh;
  geometry::Points curve;    // C_dig
  geometry::PointSet laser;  // P_ls; empty: none
  fixture::ModelOptions options;
};
// Also checks what the options do to this mesh and curve (the number of points they make).
CreateModelInput read_request(const v1::CreateModelRequest& request, const wire::Limits& limits);

struct UpdateFixtureInput {
  std::string name;
  geometry::PointSet scan;   // P̃_a
  bool provisional = false;  // a batch of an exploration under way (issue 29)
};
UpdateFixtureInput read_request(const v1::UpdateFixtureRequest& request,
                                const wire::Limits& limits);

// WireError("name: ...") unless `name` is a model name.
void require_name(const std::string& name);

}  // namespace vfreg::service
