"""``o2ca2 deploy certs FILE``: a private CA, one certificate per host, and the password dictionary.

Layout of the deployment's ``certs_dir``::

    ca.pem  ca.key                 the certificate authority (ca.key: mode 0600)
    <host>.pem  <host>.key         each host's certificate (CN = host name) and key (mode 0600)
    users.txt                      "user:password" per host, for Zenoh usrpwd (mode 0600)

Every key is EC P-256. A host certificate's subject alternative names hold the host name,
``localhost``, ``127.0.0.1`` and the host's addresses, so the same certificate serves the local
simulation and the real computer. Existing files are kept unless ``force`` is set; passwords are
random (``secrets.token_urlsafe``) and never printed.
"""

from __future__ import annotations

import datetime as dt
import ipaddress
import os
import secrets
from collections.abc import Iterable, Mapping
from pathlib import Path

from cryptography import x509
from cryptography.hazmat.primitives import hashes, serialization
from cryptography.hazmat.primitives.asymmetric import ec
from cryptography.x509.oid import ExtendedKeyUsageOID, NameOID

__all__ = ["CertPaths", "make_certs", "read_passwords"]

_VALID_DAYS = 825


class CertPaths:
    """Where one deployment's security files are (none of them need exist)."""

    def __init__(self, directory: Path) -> None:
        self.directory = directory

    @property
    def ca(self) -> Path:
        return self.directory / "ca.pem"

    @property
    def ca_key(self) -> Path:
        return self.directory / "ca.key"

    @property
    def users(self) -> Path:
        return self.directory / "users.txt"

    def cert(self, host: str) -> Path:
        return self.directory / f"{host}.pem"

    def key(self, host: str) -> Path:
        return self.directory / f"{host}.key"


def _write_private(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` readable by the owner only (created with mode 0600)."""
    path.unlink(missing_ok=True)
    fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
    with os.fdopen(fd, "wb") as out:
        out.write(data)
    os.chmod(path, 0o600)


def _key_bytes(key: ec.EllipticCurvePrivateKey) -> bytes:
    return key.private_bytes(
        serialization.Encoding.PEM,
        serialization.PrivateFormat.PKCS8,
        serialization.NoEncryption(),
    )


def _name(common_name: str, system: str) -> x509.Name:
    return x509.Name(
        [
            x509.NameAttribute(NameOID.ORGANIZATION_NAME, f"o2ca2 {system}"),
            x509.NameAttribute(NameOID.COMMON_NAME, common_name),
        ]
    )


def _make_ca(paths: CertPaths, system: str) -> tuple[x509.Certificate, ec.EllipticCurvePrivateKey]:
    key = ec.generate_private_key(ec.SECP256R1())
    now = dt.datetime.now(dt.UTC)
    name = _name(f"{system} CA", system)
    cert = (
        x509.CertificateBuilder()
        .subject_name(name)
        .issuer_name(name)
        .public_key(key.public_key())
        .serial_number(x509.random_serial_number())
        .not_valid_before(now - dt.timedelta(minutes=5))
        .not_valid_after(now + dt.timedelta(days=_VALID_DAYS))
        .add_extension(x509.BasicConstraints(ca=True, path_length=0), critical=True)
        .add_extension(
            x509.KeyUsage(
                digital_signature=True,
                content_commitment=False,
                key_encipherment=False,
                data_encipherment=False,
                key_agreement=False,
                key_cert_sign=True,
                crl_sign=True,
                encipher_only=False,
                decipher_only=False,
            ),
            critical=True,
        )
        .sign(key, hashes.SHA256())
    )
    _write_private(paths.ca_key, _key_bytes(key))
    paths.ca.write_bytes(cert.public_bytes(serialization.Encoding.PEM))
    return cert, key


def _load_ca(paths: CertPaths) -> tuple[x509.Certificate, ec.EllipticCurvePrivateKey]:
    cert = x509.load_pem_x509_certificate(paths.ca.read_bytes())
    key = serialization.load_pem_private_key(paths.ca_key.read_bytes(), password=None)
    assert isinstance(key, ec.EllipticCurvePrivateKey)
    return cert, key


def _make_host(
    paths: CertPaths,
    host: str,
    addresses: Iterable[str],
    system: str,
    ca: tuple[x509.Certificate, ec.EllipticCurvePrivateKey],
) -> None:
    ca_cert, ca_key = ca
    key = ec.generate_private_key(ec.SECP256R1())
    now = dt.datetime.now(dt.UTC)
    names: list[x509.GeneralName] = [x509.DNSName(host), x509.DNSName("localhost")]
    for address in dict.fromkeys(["127.0.0.1", *addresses]):
        try:
            names.append(x509.IPAddress(ipaddress.ip_address(address)))
        except ValueError:
            names.append(x509.DNSName(address))
    cert = (
        x509.CertificateBuilder()
        .subject_name(_name(host, system))
        .issuer_name(ca_cert.subject)
        .public_key(key.public_key())
        .serial_number(x509.random_serial_number())
        .not_valid_before(now - dt.timedelta(minutes=5))
        .not_valid_after(now + dt.timedelta(days=_VALID_DAYS))
        .add_extension(x509.BasicConstraints(ca=False, path_length=None), critical=True)
        .add_extension(x509.SubjectAlternativeName(names), critical=False)
        .add_extension(
            x509.ExtendedKeyUsage(
                [ExtendedKeyUsageOID.SERVER_AUTH, ExtendedKeyUsageOID.CLIENT_AUTH]
            ),
            critical=False,
        )
        .sign(ca_key, hashes.SHA256())
    )
    _write_private(paths.key(host), _key_bytes(key))
    paths.cert(host).write_bytes(cert.public_bytes(serialization.Encoding.PEM))


def read_passwords(path: Path) -> dict[str, str]:
    """The ``user:password`` dictionary at ``path`` (empty when the file does not exist)."""
    if not path.exists():
        return {}
    users: dict[str, str] = {}
    for line in path.read_text().splitlines():
        user, sep, password = line.partition(":")
        if sep and user:
            users[user.strip()] = password.strip()
    return users


def make_certs(
    directory: Path,
    system: str,
    hosts: Mapping[str, Iterable[str]],
    force: bool = False,
) -> list[Path]:
    """Create what is missing in ``directory`` (everything if ``force``); returns the files written.

    ``hosts`` maps each host name to the IP addresses (or DNS names) its certificate must cover.
    """
    directory.mkdir(parents=True, exist_ok=True)
    os.chmod(directory, 0o700)
    paths = CertPaths(directory)
    written: list[Path] = []
    if force or not (paths.ca.exists() and paths.ca_key.exists()):
        ca = _make_ca(paths, system)
        written += [paths.ca, paths.ca_key]
        force = True  # a new CA invalidates every host certificate
    else:
        ca = _load_ca(paths)
    for host, addresses in hosts.items():
        if force or not (paths.cert(host).exists() and paths.key(host).exists()):
            _make_host(paths, host, addresses, system, ca)
            written += [paths.cert(host), paths.key(host)]
    users = {} if force else read_passwords(paths.users)
    missing = [h for h in hosts if h not in users]
    if missing or not paths.users.exists():
        for host in missing:
            users[host] = secrets.token_urlsafe(18)
        _write_private(paths.users, "".join(f"{u}:{p}\n" for u, p in users.items()).encode())
        written.append(paths.users)
    return written
