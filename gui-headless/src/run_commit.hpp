#pragma once
// Private to the composition root: closing a run folder.

#include "auf/core/store/run_store.hpp"

namespace auf::gui {

/// Finalizes the run, writes its report into the staging folder and renames the folder into
/// place: the report is part of the atomic run folder.
void CommitWithReport(RunWriter& writer);

}  // namespace auf::gui
