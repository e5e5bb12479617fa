import pytest

from naming_server import NamingServer


@pytest.fixture
def naming_server_impl():
    return NamingServer()
