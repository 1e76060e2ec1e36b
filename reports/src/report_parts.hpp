#pragma once
// Private to reports/: how figure builders hand their panels to the report.

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "auf/core/store/run_store.hpp"
#include "auf/render/chart.hpp"
#include "auf/render/image.hpp"
#include "auf/reports/report.hpp"

namespace auf::reports::detail {

struct Panel {
  std::string label;              ///< Alt text and comparison row label.
  std::string file_stem;          ///< figures/<stem>.png (and .svg for charts).
  render::Image image;
  std::optional<std::string> svg;
};

/// Collects rendered figures by id; the report lays them out in the paper's order.
class FigureSink {
 public:
  explicit FigureSink(BuiltReport* report) : report_(report) {}
  /// Adds a figure with its panels; `note` (HTML-escaped) is appended to the caption.
  void Add(const std::string& id, const std::vector<Panel>& panels, const std::string& note = "");
  /// A chart panel: PNG and SVG from the same spec.
  static Panel Chart(const std::string& label, const std::string& file_stem, const render::ChartSpec& spec);
  /// Adds a ready HTML block (a table) under its id.
  void AddHtml(const std::string& id, const std::string& html) { blocks_[id] = html; }
  const std::map<std::string, std::string>& blocks() const { return blocks_; }

 private:
  BuiltReport* report_;
  std::map<std::string, std::string> blocks_;
};

/// A JSON file of a run folder. \throws IoError (unreadable), InputError (invalid JSON, naming the file).
nlohmann::json ReadJsonFile(const std::filesystem::path& path);

/// The initialization figures (map, inflation, free-space image, zones, regions) from floors/.
void AddInitializationFigures(const RunFolder& run, const std::vector<StoredFloor>& floors, FigureSink& sink);

/// The signal-recovery GP maps (paper Figs. 9-10) from floors/NAME_recovery_maps.json.
void AddRecoveryFigures(const RunFolder& run, const std::vector<StoredFloor>& floors, FigureSink& sink);

/// The comparison with the AuF authors' own outputs (fig-authors-map, fig-table-authors) from
/// studies/authors.json, if the run has it (`auf recover-authors --out`).
void AddAuthorsFigures(const RunFolder& run, FigureSink& sink);

/// fig-table-import from studies/import.json, if the run is an import (`auf import`).
void AddImportFigures(const RunFolder& run, FigureSink& sink);

/// The localization CDFs (paper Figs. 11-13), fig-table-localization and fig-error-map from the
/// run's error samples and floors/NAME_localization.json.
void AddLocalizationFigures(const RunFolder& run, const std::vector<StoredFloor>& floors, FigureSink& sink);

/// The survey-plan figures (region axes, survey grid, survey path) from floors/NAME_plan.json.
void AddPlanFigures(const RunFolder& run, const std::vector<StoredFloor>& floors, FigureSink& sink);

/// The radio-study figures from studies/radio.json, if the run has it.
void AddRadioStudyFigures(const RunFolder& run, const std::vector<StoredFloor>& floors, FigureSink& sink);

}  // namespace auf::reports::detail
