# The robot's side when it is behind NAT too: it dials out to clickgo-relay on a reachable
# host (the relay's --robot-port), and the consoles dial the relay's --console-port with
# relay-console-client.yaml. docs/LINK.md, "Both behind NAT".
#   clickgo-relay --robot-id webot_1 --robot-port 7700 --console-port 7800   (on the host)
#   clickgo-agent --robot webot --robot-id webot_1 --link resources/links/relay-robot-client.yaml
link:
  transport: tcp
  tcp:
    # Documentation address: replace it with the relay's address and its --robot-port.
    peers: ["203.0.113.20:7700"]
    nodelay: true
