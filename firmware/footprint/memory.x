/* QEMU's mps2-an500 map (as cyb-m7-bench), all of each bank claimed: 4 MiB ZBT SSRAM1 at 0x0000_0000
 * holds the image and the vector table, 4 MiB ZBT SSRAM2&3 at 0x2000_0000 is data. These images are
 * only measured (`cyb-footprint`), never flown: the banks are large so that linking never fails on
 * a budget, and the tool reports what the sections take, not whether they fit a given part.
 */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 4096K
  RAM   : ORIGIN = 0x20000000, LENGTH = 4096K
}
