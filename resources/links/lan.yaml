# The LAN link (what every program does without --link): UDP + shared memory, participants
# found by multicast on the local network. Robot and console on the same network.
link:
  transport: udp
  discovery:
    mode: simple
