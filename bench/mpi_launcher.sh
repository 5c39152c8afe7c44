# Sourced by the MPI benches: sets $mpirun (MPIRUN, default mpirun; exits with status 2 when it
# is missing) and $mpi_flags (--oversubscribe, and --allow-run-as-root when running as root).
mpirun=${MPIRUN:-mpirun}
command -v "$mpirun" > /dev/null || { echo "$0: $mpirun not found" >&2; exit 2; }
mpi_flags="--oversubscribe"
if [ "$(id -u)" -eq 0 ]; then mpi_flags="$mpi_flags --allow-run-as-root"; fi
