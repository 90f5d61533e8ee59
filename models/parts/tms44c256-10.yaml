# Texas Instruments TMS44C256-10: 256K x 4 fast-page-mode CMOS DRAM, 5 V (1989):
# the part of models/akashi92-dram.yaml (two chips side by side make an 8-bit voxel).
schema_version: 1
name: tms44c256-10
kind: dram
capacity_bits: 1048576        # 262,144 words x 4 bits
width_bits: 4                 # data pins DQ1-DQ4
cycle_ns: 190                 # random read cycle tRC (min)
active_power_w: 0.35          # one chip cycling at tRC (min)
standby_power_w: 0.01         # one chip with RAS and CAS high, TTL levels
price_usd: 5.75               # one chip
year: 1990                    # of the price
sources:
  capacity_bits: "TI TMS44C256 data sheet SGMS034C (May 1989), title: 262,144-word by 4-bit"
  width_bits: "TI TMS44C256 data sheet SGMS034C, title: by 4-bit"
  cycle_ns: "TI TMS44C256 data sheet SGMS034C, timing requirements table: tRC 190 ns (-10), as docs/machine-model.md"
  active_power_w: "assumption: the data sheet's ICC1 not seen here; a 5 V CMOS 1 Mbit DRAM of 1989 draws about 70 mA at minimum cycle (TI's TMS44409-80 of 1995, data sheet SMHS563 p. 6: ICC1 80 mA max), 70 mA x 5 V"
  standby_power_w: "assumption: TTL-level standby ICC2 2 mA at 5 V, as TI's TMS44409 data sheet SMHS563 p. 6"
  price_usd: "J. C. McCallum's memory price series (jcmit.net/memoryprice.htm): DRAM $46 a MB in 1990 (as quoted in E. Conway, Material World, 2023), x 0.125 MB a chip"
  year: "McCallum's series, 1990"
