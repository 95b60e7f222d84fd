# The console's side of an internet link: the console (at home, behind NAT) only connects
# out, to the robot's public address and port; everything flows both ways on that
# connection. Pairs with wan-robot-listens.yaml.
#   clickgo-console --link resources/links/wan-console-client.yaml --robot-id webot_1
link:
  transport: tcp
  tcp:
    # Client only: no listen_port. Documentation address: replace it with the robot's
    # public address (an IPv4 address or a DNS name) and port.
    peers: ["203.0.113.7:7700"]
    nodelay: true
  # With TLS on the robot, the console needs the CA to check the robot's certificate (and
  # may have a certificate of its own, which Fast DDS 2.9.1 does not check).
  # tls:
  #   ca_file: tls/ca.pem
  #   verify_peer: true
