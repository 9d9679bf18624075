#!/usr/bin/env bash
# A tuning run as a Slurm job (docs/CLUSTER.md): task 0 coordinates and alone writes the
# trial database, every other task plays matches. Give the database's path on a local
# disk of the node the job starts on, the run's name, then any further tune options:
#
#   sbatch --ntasks=65 --time=08:30:00 docs/cluster/teamtune.sbatch /scratch/me/teamtune.db overnight \
#       --algorithm CMAES --matches 32 --max-time 8h --opponents mrb,simple,chaser
#
# The same command resumes the run after a failure, a cancellation or the time limit.
# TEAMTUNE names the binary (default: teamtune on the PATH); TEAMTUNE_LAUNCH the launcher
# (default: srun --mpi=pmix; the tests run this script with mpirun instead).
#SBATCH --job-name=teamtune
#SBATCH --ntasks=17
#SBATCH --time=08:30:00
#SBATCH --output=teamtune-%j.out
set -euo pipefail

if [ $# -lt 2 ]; then
  echo "usage: sbatch [--ntasks=N] teamtune.sbatch DATABASE RUN [tune options...]" >&2
  exit 2
fi
database=$1
run=$2
shift 2
teamtune=${TEAMTUNE:-teamtune}
read -r -a launch <<< "${TEAMTUNE_LAUNCH:-srun --mpi=pmix}"

# SQLite's write-ahead log needs one machine's shared memory and locks: never a network
# file system (docs/CLUSTER.md, "Where the database lives")
directory=$(dirname -- "$database")
if [ ! -d "$directory" ]; then
  echo "teamtune.sbatch: DATABASE = '$database': the directory $directory does not exist" >&2
  exit 2
fi
filesystem=$(stat -f -c %T -- "$directory")
case "$filesystem" in
  nfs* | lustre | gpfs | cifs | smb* | beegfs | ceph | fuse*)
    echo "teamtune.sbatch: DATABASE = '$database' is on $filesystem, a network file system; put it on a" \
         "local disk of $(hostname) (docs/CLUSTER.md)" >&2
    exit 2
    ;;
esac

exec "${launch[@]}" "$teamtune" tune --db "$database" --run "$run" --executor mpi "$@"
