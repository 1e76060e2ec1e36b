#pragma once
// Private to the composition root: `auf import`'s reading, cleaning and pairing, per floor.

#include <nlohmann/json.hpp>
#include <vector>

#include "auf/gui/pipeline.hpp"
#include "real_data_stage.hpp"

namespace auf::gui {

struct ImportedLogs {
  std::vector<ImportedFloor> floors;
  ImportDiagnostics diagnostics;
  PairingResult pairing;          ///< On the merged survey log (before the split by floor).
  ScanLog radios;                 ///< The merged, cleaned survey before pairing (the pairs' indices).
  nlohmann::json summary;         ///< studies/import.json (RunImport adds the exclusions, pruning included)
};

/// Reads every input of the request, cleans and pairs, splits by floor. \throws auf::Error.
ImportedLogs ReadImport(const ImportRequest& request);

}  // namespace auf::gui

namespace auf::gui {
/// `auf import auf-export DIR`: the databases and maps of an `auf export --format csv` folder as
/// a run. \throws auf::Error.
std::filesystem::path ImportExport(const ImportRequest& request, const std::filesystem::path& out_dir);
}  // namespace auf::gui
