# A SLURM cluster through submitit: each sweep job is one task of an sbatch job array.
#   python experiments/run.py -m hydra/launcher=slurm hydra.launcher.partition=cpu \
#       experiment=heli_course plant=heli_yaw_light,heli_yaw,heli_yaw_heavy recording=off
# Needs hydra-submitit-launcher (pip install -e '.[cluster]'), run from a login node
# whose file system (the project, its venv, hydra.sweep.dir) the compute nodes share.
# The sweep's process waits for every job, then exits as a sweep does (README
# "Reliability"); each job's stdout/stderr are in <sweep dir>/.submitit/<job id>/.
# Every key of submitit_slurm can be set (hydra.launcher.KEY=...); the ones that matter:
defaults:
  - submitit_slurm
  - _self_

partition: null          # sbatch --partition; null: the cluster's default partition
timeout_min: 60          # wall-clock limit per job [min]; SLURM then sends SIGTERM, which a
                         # run turns into status "interrupted" with its files written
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
