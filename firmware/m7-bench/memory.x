/* QEMU's mps2-an500 (Cortex-M7, the AN385 memory map): 4 MiB ZBT SSRAM1 at 0x0000_0000 holds the
 * image and the vector table, 4 MiB ZBT SSRAM2&3 at 0x2000_0000 is data. Only part of each is
 * claimed, so the image also fits any MPS2 FPGA image with a smaller map.
 *
 * The stack runs from the top of RAM down to the end of .bss/.uninit: about 800 KiB once the two
 * ESKFs (about 56 KiB each: the converged filter and the working copy) and the MPC benches (about
 * 120 KiB: a solver, its cost and step scratch, an `MpcController` and its path) sit in their
 * statics. The firmware uses about 240 KiB of it (its `stack` record: building the MPC statics
 * passes them through the stack); it panics if the stack reaches the statics.
 */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 1024K
  RAM   : ORIGIN = 0x20000000, LENGTH = 1024K
}
