/* QEMU's mps2-an500 (Cortex-M7, the AN385 memory map, as cyb-m7-bench): 4 MiB ZBT SSRAM1 at
 * 0x0000_0000 holds the image and the vector table, 4 MiB ZBT SSRAM2&3 at 0x2000_0000 is data and
 * the stack. The PIL firmware checks the stack's behaviour, not whether it fits a part (that is
 * `cyb-footprint`'s and the board crate's report), so it claims every byte of both banks.
 */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 4096K
  RAM   : ORIGIN = 0x20000000, LENGTH = 4096K
}
