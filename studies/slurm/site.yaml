# An example Slurm profile for `gslrun sweep STUDY --executor slurm --cluster
# site.yaml`, as docs/how-to/run-on-slurm.md describes it ("What you must set
# for your site"; `gslrun docs how-to/run-on-slurm` prints the page). Every
# field may be left out, and the command line's options override it. The
# partition, account, sbatch and setup values are placeholders: set them for
# your site or delete them, then look before you submit:
#   gslrun sweep study.yaml --executor slurm --cluster site.yaml --dry-run
partition: compute        # sbatch --partition (default: the site's default partition)
account: my-project       # sbatch --account, where the site charges jobs to one
time: "04:00:00"          # each job's time limit: minutes, MM:SS, HH:MM:SS, D-HH[:MM[:SS]]
                          # (default: 3 x each job's estimate, at least 30 min); a job that
                          # reaches it is recorded failed
ranks: 4                  # MPI ranks per run: sbatch --ntasks (default 1)
cpus_per_rank: 1          # sbatch --cpus-per-task (default 1)
nodes: 1                  # sbatch --nodes (default 1; ranks must be a multiple of it)
mem: 8G                   # sbatch --mem, per node (default: the site's)
launcher: mpirun          # mpirun (default) or srun, to start the ranks inside the job
launcher_args: []         # e.g. ["--mpi=pmix"] with srun, or binding options for mpirun
sbatch: ["--qos=normal", "--constraint=skylake"]   # any other sbatch option
setup: ["module load openmpi liggghts"]            # shell lines run before the job's Python
python: null              # the Python of the jobs (default: the one running gslrun)
poll_s: 15                # seconds between two looks at squeue (default 15)
