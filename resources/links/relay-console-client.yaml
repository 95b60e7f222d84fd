# A console reaching a robot behind NAT through clickgo-relay (the relay's --console-port).
# Pairs with relay-robot-client.yaml.
#   clickgo-console --link resources/links/relay-console-client.yaml --robot-id webot_1
link:
  transport: tcp
  tcp:
    # Documentation address: replace it with the relay's address and its --console-port.
    peers: ["203.0.113.20:7800"]
    nodelay: true
