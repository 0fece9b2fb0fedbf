# A SLURM cluster through submitit: each sweep job is one task of an sbatch job array.
# Needs the extra `cluster`; usage: docs/howto/sweeps.md, notes: docs/presets.md#launcherslurm
defaults:
  - submitit_slurm
  - _self_

partition: null          # sbatch --partition; null: the cluster's default partition
timeout_min: 60          # wall-clock limit per job [min]; SLURM then sends SIGTERM, which a
cpus_per_task: 1         # a run is one thread (numba kernels, one MuJoCo model)
mem_gb: 2                # per job [GB]; a 35 s run with recording=file needs well under 1
nodes: 1
tasks_per_node: 1
array_parallelism: 64    # at most this many jobs of the sweep run at once
account: null            # sbatch --account, --qos, --constraint; null: not passed
qos: null
constraint: null
setup: null              # shell lines run before each job, e.g. ['source .venv/bin/activate']
additional_parameters: {}  # any other sbatch option, e.g. {mail-type: END}
