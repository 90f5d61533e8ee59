# ISSI IS61WV12816DBLL-10: 128K x 16 high-speed asynchronous CMOS static RAM, 10 ns, 3.3 V (today's).
schema_version: 1
name: is61wv12816dbll-10
kind: sram
capacity_bits: 2097152        # 131,072 words x 16 bits
width_bits: 16                # data pins I/O0-I/O15
cycle_ns: 10                  # read cycle = access time
active_power_w: 0.135         # one chip while it cycles (typical)
standby_power_w: 0.000012     # one chip deselected, CMOS levels (typical)
price_usd: 2.5                # one chip
year: 2024                    # of the price
sources:
  capacity_bits: "ISSI IS61WV12816DALL/DBLL data sheet (Rev. E, 01/10/2013), p. 1: 2,097,152-bit, 131,072 words by 16 bits"
  width_bits: "ISSI IS61WV12816DBLL data sheet, p. 1: by 16 bits"
  cycle_ns: "ISSI IS61WV12816DBLL data sheet, p. 1: access time 8, 10, 12, 20 ns; assumption: read cycle = access time, as for asynchronous SRAMs"
  active_power_w: "ISSI IS61WV12816DBLL data sheet, p. 1 (Features): low active power 135 mW (typical)"
  standby_power_w: "ISSI IS61WV12816DBLL data sheet, p. 1 (Features): low standby power 12 uW (typical), CMOS standby"
  price_usd: "assumption: distributor price of a 2 Mbit asynchronous SRAM in thousands, 2024, about $2.50; not a quoted price"
  year: "the year of the price's assumption"
