tls_cert: /nonexistent/cert.pem
tls_key: /nonexistent/key.pem
