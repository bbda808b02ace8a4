"""The web CAD tool: a FastAPI app serving one static page and a JSON API."""

from jawopt.web.app import ServerConfig, create_app, serve

__all__ = ["ServerConfig", "create_app", "serve"]
