# Texas Instruments TMS44400-80: 1M x 4 fast-page-mode CMOS DRAM, 5 V (4 Mbit, early 1990s).
schema_version: 1
name: tms44400-80
kind: dram
capacity_bits: 4194304        # 1,048,576 words x 4 bits
width_bits: 4                 # data pins
cycle_ns: 150                 # random read cycle tRC (min)
active_power_w: 0.4           # one chip cycling at tRC (min)
standby_power_w: 0.01         # one chip with RAS and CAS high, TTL levels
price_usd: 15.0               # one chip
year: 1993                    # of the price
sources:
  capacity_bits: "TI TMS44400 data sheet SMHS562C (May 1995), title: 1048576-word by 4-bit"
  width_bits: "TI TMS44400 data sheet SMHS562C, title: by 4-bit"
  cycle_ns: "assumption: tRC of an 80 ns (tRAC) 4 Mbit DRAM is about 150 ns; the timing table of SMHS562C not seen here"
  active_power_w: "assumption: ICC1 80 mA max at 5 V as the same family's TMS44409-80 (data sheet SMHS563, July 1995, p. 6)"
  standby_power_w: "TI TMS44409 data sheet SMHS563 p. 6 (same family): ICC2 2 mA, TTL levels, x 5 V; assumption that the TMS44400 matches"
  price_usd: "assumption: about $30 a MB of DRAM in 1993 (J. C. McCallum's memory price series, jcmit.net/memoryprice.htm; the 1993 figure not verified here), x 0.5 MB a chip"
  year: "the year of the price's assumption"
