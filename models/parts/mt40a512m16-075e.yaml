# Micron MT40A512M16 (DDR4-2666, speed grade -075E): 8 Gbit DDR4 SDRAM, 512M x 16, 1.2 V (today's).
schema_version: 1
name: mt40a512m16-075e
kind: dram
capacity_bits: 8589934592     # 536,870,912 words x 16 bits
width_bits: 16                # data pins DQ0-DQ15
cycle_ns: 46                  # random read cycle tRC (ACTIVATE to ACTIVATE, same bank)
active_power_w: 0.07          # one chip cycling ACTIVATE-READ-PRECHARGE at tRC
standby_power_w: 0.04         # one chip precharged, idle (clock running)
price_usd: 3.0                # one chip
year: 2024                    # of the price
sources:
  capacity_bits: "assumption: the part number MT40A512M16 reads 512 Meg x 16 (Micron's naming), 8 Gbit; the data sheet's addressing table not seen here"
  width_bits: "assumption: x16 from the part number, as capacity_bits"
  cycle_ns: "assumption: tRC of DDR4-2666 is about 46 ns (tRAS 32 ns + tRP 14 ns); the speed-bin table not seen here"
  active_power_w: "assumption: IDD0 about 58 mA at VDD 1.2 V for an 8 Gbit x16 part; the IDD table not seen here"
  standby_power_w: "assumption: IDD2N about 34 mA at VDD 1.2 V (precharge standby); the IDD table not seen here"
  price_usd: "assumption: spot price of an 8 Gbit DDR4 chip, 2024, about $3; not a quoted price"
  year: "the year of the price's assumption"
