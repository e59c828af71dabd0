# batch: many sessions' builds as one job graph (per session the neutral, then its takes, then the
# assembly), run on Slurm through its commands or on this machine by a bounded pool of processes.
# It drives the facecap executable's stage commands, so it links no layer that builds models.
facecap_layer(batch
  SOURCES
    src/batch_record.cpp
    src/batch_runs.cpp
    src/batch_status.cpp
    src/job_graph.cpp
    src/local_runner.cpp
    src/slurm_client.cpp
    src/slurm_scripts.cpp
    src/stage_list.cpp
    src/stage_resources.cpp
    src/subprocess.cpp
  DEPENDS
    facecap::core
    nlohmann_json::nlohmann_json
)
