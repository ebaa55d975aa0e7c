#pragma once
// Runs count jobs on a few threads (folio-pack: one pdftoppm or one page at a time per core),
// each job taken when a thread is free. The first exception a job throws stops the others from
// starting new jobs and is rethrown by runJobs once every thread has finished.
#include <atomic>
#include <functional>

namespace folio::pack {

// Threads to use by default: the machine's cores (at least 1).
int defaultWorkers();

// job(index, worker): index 0..count-1, worker 0..workers-1 (for per-thread scratch). stop is
// set when a job failed; long jobs should poll it (and g_interrupted) and return early.
void runJobs(int count, int workers, const std::function<void(int index, int worker)>& job,
             std::atomic<bool>& stop);

}  // namespace folio::pack
