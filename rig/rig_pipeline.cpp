// The one set-up of the loop on a rig, in the order a live rig needs: nothing moves before the
// alignment has passed.
#include "rig/rig_pipeline.h"

#include "tracker/registry.h"

namespace rgbt::rig {
namespace {

drivers::ServoConfig servo_on(const RigSettings& settings, Rig& rig) {
  drivers::ServoConfig servo = settings.servo;
  servo.focal_px = rig.focal_px();
  return servo;
}

calibration::DriftMonitorConfig drift_watch(const RigSettings& settings,
                                            const drivers::CameraConfig& ccd) {
  calibration::DriftMonitorConfig drift;
  drift.estimator.width = ccd.width;
  drift.estimator.height = ccd.height;
  drift.estimator.search_px = settings.calibration.drift_search_px;
  drift.estimator.decimation = settings.calibration.drift_decimation;
  drift.every = settings.calibration.drift_every;
  drift.smoothing = settings.calibration.drift_smoothing;
  drift.max_motion_px = settings.calibration.drift_max_motion_px;
  drift.tolerance_px = settings.calibration.policy.tolerance_px;
  return drift;
}

}  // namespace

RigPipeline::RigPipeline(Rig& rig, const RigSettings& settings, const RigLoopConfig& loop,
                         const StartupCheck* check)
    : rig_(rig),
      visible_(rig.ccd(), CaptureBand::visible, settings.thermal_mapping),
      thermal_(rig.thermal(), CaptureBand::thermal, settings.thermal_mapping),
      tracker_(make_tracker(settings.tracker)),
      servo_(servo_on(settings, rig)) {
  drivers::convert_on_calling_thread();
  drivers::Camera& ccd = rig.ccd();
  ccd.start();
  rig.thermal().start();
  if (check != nullptr) {
    alignment_ = check_alignment_at_start(settings, ccd, rig.thermal(), rig.clock(), *check,
                                          rig.collimator());
    // A thermal camera of another size is always registered: the tracker needs both bands on
    // the CCD's grid.
    const cv::Size ccd_size(ccd.granted().width, ccd.granted().height);
    if (!alignment_.model.matrix.isIdentity() || thermal_.frame_size() != ccd_size)
      thermal_.register_onto_ccd(alignment_.model, ccd_size);
  }
  rig.home();  // only once the alignment passed: a refused rig does not move
  loop_.emplace(rig.clock(), visible_, thermal_, *tracker_, rig.table(), servo_, loop);
  if (check != nullptr && settings.calibration.drift_every > 0)
    loop_->watch_alignment(&drift_.emplace(drift_watch(settings, ccd.granted())));
}

LoopReport RigPipeline::drive(const LoopRun& run) {
  return drive_loop(*loop_, visible_, thermal_, rig_.table(), rig_.clock(), run);
}

}  // namespace rgbt::rig
