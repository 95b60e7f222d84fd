# Discovery through a server instead of multicast, for networks without multicast (a VPN
# such as WireGuard, some Wi-Fi): every node of the deployment is a client of the server
#   fast-discovery-server -i 0 -l 10.8.0.1 -p 11811
# (Debian package fastdds-tools) and the participants it introduces then talk directly by
# UDP, so they must reach each other's addresses (they do on a VPN).
link:
  transport: udp
  discovery:
    mode: client
    # The server's address and port (documentation address: replace it), and its -i id.
    servers: ["10.8.0.1:11811"]
    server_id: 0
