#pragma once

/// @file
/// Umbrella header: every public graspkit header of the core, mechanics, geometry, quality and
/// image layers. Not included: graspkit/io/ (needs graspkit::io, libstb) and graspkit/collision/
/// (needs graspkit::collision, libccd). graspkit/quality/batch.hpp uses <thread>: link
/// graspkit::parallel.

#include "graspkit/core/constants.hpp"
#include "graspkit/core/error.hpp"
#include "graspkit/core/types.hpp"
#include "graspkit/geometry/origin_query.hpp"
#include "graspkit/geometry/quickhull.hpp"
#include "graspkit/image/affordance.hpp"
#include "graspkit/image/antipodal.hpp"
#include "graspkit/image/camera.hpp"
#include "graspkit/image/depth_jet.hpp"
#include "graspkit/image/hole_filling.hpp"
#include "graspkit/image/labels.hpp"
#include "graspkit/image/morphology.hpp"
#include "graspkit/image/normals.hpp"
#include "graspkit/image/rotation.hpp"
#include "graspkit/mechanics/contact_model.hpp"
#include "graspkit/mechanics/contact_wrenches.hpp"
#include "graspkit/mechanics/friction_cone.hpp"
#include "graspkit/mechanics/grasp_matrix.hpp"
#include "graspkit/mechanics/wrench_space.hpp"
#include "graspkit/quality/batch.hpp"
#include "graspkit/quality/ferrari_canny.hpp"
#include "graspkit/quality/force_closure.hpp"
#include "graspkit/quality/grasp_matrix_metrics.hpp"
#include "graspkit/quality/gws_volume.hpp"
#include "graspkit/quality/min_norm_point.hpp"
#include "graspkit/quality/quality_options.hpp"
#include "graspkit/quality/quality_workspace.hpp"
#include "graspkit/quality/two_contact.hpp"
