// main() of the FEM tests: MPI (deal.II's MPI_InitFinalize, one thread) around
// GoogleTest. Serial tests run on MPI_COMM_WORLD with one rank; the MPI test
// binary runs under mpirun -np 2 (ctest).
#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

int main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
