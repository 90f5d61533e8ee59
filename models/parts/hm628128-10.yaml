# Hitachi HM628128-10: 128K x 8 CMOS static RAM, 100 ns, 5 V (sold from about 1990).
# The paper's 512^3 machine on this chip: 2 chips a 256 KiB bank, 3,072 chips (docs/cost.md).
schema_version: 1
name: hm628128-10
kind: sram
capacity_bits: 1048576        # 131,072 words x 8 bits
width_bits: 8                 # data pins I/O0-I/O7
cycle_ns: 100                 # read cycle = access time, -10 grade
active_power_w: 0.075         # one chip while it cycles (typical)
standby_power_w: 0.00001      # one chip deselected, CMOS levels (typical)
price_usd: 30.0               # one chip
year: 1991                    # of the price
sources:
  capacity_bits: "Hitachi HM628128A Series data sheet (Rev. X, Jan. 1995), p. 1: 131,072-word x 8-bit"
  width_bits: "Hitachi HM628128A Series data sheet, p. 1 and pin description: I/O0-I/O7"
  cycle_ns: "Hitachi HM628128A Series data sheet, p. 1: access time 100 ns (-10), equal access and cycle times"
  active_power_w: "Hitachi HM628128A Series data sheet, p. 1 (Features): active 75 mW (typ) at 5 V"
  standby_power_w: "Hitachi HM628128A Series data sheet, p. 1 (Features): standby 10 uW (typ)"
  price_usd: "assumption: static RAM sold at about 5 times DRAM's price a bit; DRAM was $46 a MB in 1990 (J. C. McCallum's memory price series, jcmit.net/memoryprice.htm, as quoted in E. Conway, Material World, 2023), so 0.125 MB of SRAM is about $30; not a quoted price of this chip"
  year: "the year of the price's assumption"
