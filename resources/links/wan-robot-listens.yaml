# The robot's side of an internet link: the robot accepts TCP connections on port 7700.
# Its router forwards public TCP port 7700 to it (same port number on both sides, or set
# wan_port to the public one); the console connects to it with wan-console-client.yaml.
#   clickgo-agent --link resources/links/wan-robot-listens.yaml ...
link:
  transport: tcp
  tcp:
    listen_port: 7700
    # The router's public IPv4, announced to the consoles (leave "" when the robot itself
    # has a public address). Documentation address: replace it with yours.
    wan_address: "203.0.113.7"
    nodelay: true
  # TLS on the connections (optional, recommended): the robot needs its certificate and key;
  # the console checks them against the CA. Relative paths are relative to this file.
  # Fast DDS 2.9.1 does not check the consoles' certificates: also run DDS Security
  # (--security DIR) to keep unknown consoles out (docs/SECURITY.md).
  # tls:
  #   ca_file: tls/ca.pem
  #   cert_file: tls/robot.pem
  #   key_file: tls/robot.key
  #   verify_peer: true
