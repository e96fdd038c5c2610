// The annotation workbench: one source (a capture session or a sequence folder) served to a
// browser through the operator's HTTP layer, so that a person cuts it into sequences, annotates
// each in two stages, ticks its attributes and exports a dataset (docs/annotation.md).
#pragma once

#include <filesystem>
#include <functional>
#include <mutex>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "eval/sequence_images.h"
#include "operator/annotation/dataset_export.h"
#include "operator/annotation/sequence_annotation.h"
#include "operator/http/operator_server.h"

namespace rgbt::op {

struct WorkbenchSettings {
  ListenSettings http;                // where it listens and its token, as for the console
  std::filesystem::path save_folder;  // each cut's annotation, saved after every change
  std::filesystem::path export_root;  // datasets are exported to folders under it
};

class Workbench {
 public:
  // Reads the saves already in settings.save_folder (the cuts of an earlier sitting) and listens.
  Workbench(const std::filesystem::path& source, const WorkbenchSettings& settings);
  ~Workbench();
  Workbench(const Workbench&) = delete;
  Workbench& operator=(const Workbench&) = delete;

  // Where it listens and its token.
  const OperatorServer& server() const { return server_; }

 private:
  struct Cut {
    AnnotatedSequence made;  // as cut from the source: name, frame range, boxes as they stood
    SequenceAnnotation annotation;
    // Each frame's box luma (LI) and the box it was measured in: re-read only where it moved.
    mutable std::vector<std::pair<Box, double>> luma;
  };

  // A JPEG drawn from the request's query at `path`, behind may_read; a Refusal answered as JSON.
  void picture_get(const char* path, const std::function<cv::Mat(const nlohmann::json&)>& draw);
  void picture_routes();
  cv::Mat contact_sheet(const Cut& cut) const;
  void cut_routes();
  void stage_routes();
  void output_routes();
  nlohmann::json source_json() const;
  nlohmann::json cut_json(const Cut& cut) const;
  nlohmann::json cuts_json() const;
  // The cut body.sequence names, else a 400 naming `sequence`.
  Cut& cut_of(const nlohmann::json& body);
  // body[key] (a frame of the source, as the timeline numbers it) as a frame of `cut`.
  std::size_t frame_in(const Cut& cut, const nlohmann::json& body, const char* key = "frame") const;
  // `change` on the cut body.sequence names, then its save; answers with the cut's state.
  nlohmann::json edit(const nlohmann::json& body, const std::function<void(Cut&)>& change);
  void add_cut(std::size_t first, std::size_t last, Band reliable);
  // Stage one's band for frames first..last: the one the tracker weighed more there, by the
  // session's record, else the CCD.
  Band suggested_band(std::size_t first, std::size_t last) const;
  void save(const Cut& cut) const;
  // The cut as the export takes it, its suggestions measured on the annotated boxes.
  AnnotatedSequence for_export(const Cut& cut) const;
  std::vector<double> luma_of(const Cut& cut, const std::vector<Box>& boxes) const;

  AnnotationSource source_;
  eval::SequenceFiles files_;
  int width_ = 0;
  int height_ = 0;
  WorkbenchSettings settings_;
  mutable std::mutex mutex_;  // the request threads share the cuts
  std::vector<Cut> cuts_;
  OperatorServer server_;  // last: it stops taking calls before the cuts go
};

}  // namespace rgbt::op
